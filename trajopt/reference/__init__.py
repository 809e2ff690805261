"""The :class:`Reference` type: time-sampled targets a controller tracks.

The dataclass (:mod:`.reference`), its samples (:mod:`.sample`), the numba sampling
kernel (:mod:`.kernel`), the checks (:mod:`.validation`), periodic repetition
(:mod:`.periodic`) and the ``.npz`` files (:mod:`.file`).
"""

from quadwbc.trajopt.reference.file import FILE_FORMAT_VERSION
from quadwbc.trajopt.reference.online import OnlineReference
from quadwbc.trajopt.reference.reference import Reference
from quadwbc.trajopt.reference.sample import ReferenceSample, SampleBuffer

__all__ = ["FILE_FORMAT_VERSION", "OnlineReference", "Reference", "ReferenceSample", "SampleBuffer"]
