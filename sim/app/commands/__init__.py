"""Sub-commands of ``quad``; each module exposes ``register(subparsers)``."""
