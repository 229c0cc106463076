"""Python tools of the landmark explorer (Taylor & Kriegman, ICRA 1993).

Modules:
    lcmtypes     the generated LCM types of lcm_types/, importable from the build
    framesource  a lockstep source of synthetic sensor frames, for bring-up and tests
"""

__all__ = ["lcmtypes", "framesource"]
