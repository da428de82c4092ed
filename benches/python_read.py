"""Reference figures for BENCHMARKS.md: a record read with h5py, pandas or the Python mcap
package (what a lab would otherwise use), best of 5; the readers are python_shapes.py's.

  .venv-xtest/bin/python benches/python_read.py FILE.h5 FILE.mcap [FILE.csv ...]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from python_shapes import timed  # noqa: E402

timed(sys.argv[1:])
