#!/usr/bin/python3
"""brio_wu_1d: the same figure and numbers as examples/brio_wu/plot.py (which see)."""
import os, runpy, sys  # noqa: E401
sys.exit(runpy.run_path(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "brio_wu", "plot.py"))["main"]())
