#!/usr/bin/python3
"""brio_wu_1d: the same figure and numbers as examples/brio_wu/plot.py (which see)."""
import os, runpy, sys  # noqa: E401
here = os.path.dirname(os.path.abspath(__file__))
sys.exit(runpy.run_path(os.path.join(here, "..", "brio_wu", "plot.py"))["main"]())
