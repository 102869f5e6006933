"""The closed-loop harness (fuel_loop.py: the plant's fuel system and one FCMC) is a test helper."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
