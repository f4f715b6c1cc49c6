"""benchmr: a benchmark framework for motion planning of wheeled mobile robots."""

__version__ = "0.1.0"
