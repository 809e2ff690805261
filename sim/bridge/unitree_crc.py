"""The ``crc`` field of Unitree's ``LowCmd_`` and ``LowState_``: CRC-32 over the C struct.

Unitree's drives check, and its SDK computes, a CRC-32 (generator ``0x04C11DB7``, start
``0xFFFFFFFF``, no reflection, no final XOR) over the message laid out as its C struct
(natural alignment, little-endian), taken as 32-bit words, all but the last (the ``crc``
itself). Per word ``w`` and per bit ``b`` of it, most significant first:

    c <- (c << 1) xor (0x04C11DB7 if msb(c) else 0);   c <- c xor (0x04C11DB7 if b else 0)

The update is linear over GF(2) in ``(c, w)``: ``c' = c F xor w G`` with 32 x 32 bit
matrices ``F`` (the 32 shifts) and ``G`` (the injections of the data bits), so over
``n`` words ``c_n = c_0 F^n xor sum_k w_k G F^(n-1-k)``: one matrix product of the
message's bits with a ``(32 n, 32)`` table built once per message size, instead of
``32 n`` Python steps.
"""

from __future__ import annotations

from dataclasses import fields, is_dataclass
from functools import lru_cache

import numpy as np

from quadwbc.sim.bridge.unitree_messages import MOTORS

POLY = 0x04C11DB7
INIT = 0xFFFFFFFF

_MOTOR_CMD = [("mode", "u1"), ("q", "<f4"), ("dq", "<f4"), ("tau", "<f4"), ("kp", "<f4"),
              ("kd", "<f4"), ("reserve", "<u4", 3)]
_MOTOR_STATE = [("mode", "u1"), ("q", "<f4"), ("dq", "<f4"), ("ddq", "<f4"),
                ("tau_est", "<f4"), ("q_raw", "<f4"), ("dq_raw", "<f4"), ("ddq_raw", "<f4"),
                ("temperature", "u1"), ("lost", "<u4"), ("reserve", "<u4", 2)]
_IMU = [("quaternion", "<f4", 4), ("gyroscope", "<f4", 3), ("accelerometer", "<f4", 3),
        ("rpy", "<f4", 3), ("temperature", "u1")]
_BMS_CMD = [("off", "u1"), ("reserve", "u1", 3)]
_BMS_STATE = [("version_high", "u1"), ("version_low", "u1"), ("status", "u1"), ("soc", "u1"),
              ("current", "<i4"), ("cycle", "<u2"), ("bq_ntc", "u1", 2), ("mcu_ntc", "u1", 2),
              ("cell_vol", "<u2", 15)]
_HEADER = [("head", "u1", 2), ("level_flag", "u1"), ("frame_reserve", "u1"),
           ("sn", "<u4", 2), ("version", "<u4", 2), ("bandwidth", "<u2")]


def _struct(spec) -> np.dtype:
    return np.dtype(spec, align=True)


#: ``LowCmd_`` as Unitree's C struct (812 bytes).
LOW_CMD_C = _struct(_HEADER + [
    ("motor_cmd", _struct(_MOTOR_CMD), MOTORS), ("bms_cmd", _struct(_BMS_CMD)),
    ("wireless_remote", "u1", 40), ("led", "u1", 12), ("fan", "u1", 2), ("gpio", "u1"),
    ("reserve", "<u4"), ("crc", "<u4")])
#: ``LowState_`` as Unitree's C struct (1180 bytes).
LOW_STATE_C = _struct(_HEADER + [
    ("imu_state", _struct(_IMU)), ("motor_state", _struct(_MOTOR_STATE), MOTORS),
    ("bms_state", _struct(_BMS_STATE)), ("foot_force", "<i2", 4), ("foot_force_est", "<i2", 4),
    ("tick", "<u4"), ("wireless_remote", "u1", 40), ("bit_flag", "u1"), ("adc_reel", "<f4"),
    ("temperature_ntc1", "u1"), ("temperature_ntc2", "u1"), ("power_v", "<f4"),
    ("power_a", "<f4"), ("fan_frequency", "<u2", 4), ("reserve", "<u4"), ("crc", "<u4")])


def _fill(out: np.ndarray, msg) -> None:
    """Copy the fields of an IDL dataclass into a C-layout record (recursively)."""
    for f in fields(msg):
        value = getattr(msg, f.name)
        sub = out.dtype[f.name]
        if sub.subdtype is not None and sub.subdtype[0].names:  # an array of structs
            for name in sub.subdtype[0].names:
                out[f.name][name] = [getattr(v, name) for v in value]
        elif is_dataclass(value):
            _fill(out[f.name], value)
        elif isinstance(value, (bytes, bytearray)):  # a received uint8 array
            out[f.name] = np.frombuffer(value, dtype=np.uint8)
        else:
            out[f.name] = value


def c_bytes(msg) -> bytes:
    """The message laid out as Unitree's C struct (``LowCmd_`` or ``LowState_``)."""
    dtype = {"LowCmd_": LOW_CMD_C, "LowState_": LOW_STATE_C}[type(msg).__name__]
    rec = np.zeros((), dtype=dtype)
    _fill(rec, msg)
    return rec.tobytes()


def _step(c: int, w: int) -> int:
    """One word of the bitwise update (module docstring)."""
    for bit in range(31, -1, -1):
        c = ((c << 1) & 0xFFFFFFFF) ^ (POLY if c & 0x80000000 else 0)
        if (w >> bit) & 1:
            c ^= POLY
    return c


def _bits(x: int) -> np.ndarray:
    return (x >> np.arange(31, -1, -1, dtype=np.uint64)) & 1


_WEIGHTS = 1 << np.arange(31, -1, -1, dtype=np.int64)


def _matrix(f) -> np.ndarray:
    """The 32 x 32 GF(2) matrix ``M`` of a linear map on words: ``bits(f(x)) = bits(x) M``."""
    return np.array([_bits(f(1 << (31 - i))) for i in range(32)], dtype=np.int64)


@lru_cache(maxsize=4)
def _table(n: int) -> tuple[np.ndarray, np.ndarray]:
    """``(bits(INIT) F^n, K)`` with ``K`` the ``(32 n, 32)`` stack of ``G F^(n-1-k)``."""
    f, g = _matrix(lambda c: _step(c, 0)), _matrix(lambda w: _step(0, w))
    power = np.eye(32, dtype=np.int64)
    blocks = [None] * n
    for k in range(n - 1, -1, -1):
        blocks[k] = (g @ power) % 2
        power = (power @ f) % 2
    const = (_bits(INIT).astype(np.int64) @ power) % 2
    return const.astype(float), np.vstack(blocks).astype(float)  # float: a BLAS product


def crc32_words(words: np.ndarray) -> int:
    """The CRC of 32-bit words (``uint32``) by the GF(2) table (module docstring)."""
    words = np.asarray(words, dtype=">u4")  # most significant byte first
    const, table = _table(len(words))
    bits = np.unpackbits(words.view(np.uint8)).astype(float)
    out = (const + bits @ table).astype(np.int64) % 2  # sums < 2^53: exact in float
    return int(out @ _WEIGHTS)


def unitree_crc(msg) -> int:
    """The ``crc`` Unitree's SDK gives ``msg``: over its C layout's words but the last."""
    raw = c_bytes(msg)
    return crc32_words(np.frombuffer(raw, dtype="<u4")[:-1])
