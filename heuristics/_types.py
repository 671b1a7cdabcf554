"""The array type aliases of the package (numpy arrays by element type), defined once."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
"""float64 array (positions [m], times [s], ...; shapes in each function's docstring)."""
BoolArray = NDArray[np.bool_]
"""bool array (masks)."""
IntArray = NDArray[np.int64]
"""int64 array (indices, counts)."""
