"""Sub-commands of the ``smallpert`` program, one module each.

Each module defines ``register(subparsers)``, which adds its parser and sets
``func`` to a handler taking the parsed arguments and returning an exit status. Module
top levels import only the standard library, so that building the parser stays cheap;
numeric libraries are imported inside the handlers.
"""
