"""Code written by :mod:`derivation`; never edited by hand (``smallpert derive``)."""
