"""A motion law: the tuple and union of the law classes (a law is an instance of one of them)."""

from .laws import Cycloidal, PointToPoint
from .spline import SplineLaw

#: The motion-law classes: a law is an instance of one of them (``isinstance(x, LAWS)``).
LAWS = (Cycloidal, PointToPoint, SplineLaw)
#: A motion law, for annotations.
Law = Cycloidal | PointToPoint | SplineLaw
