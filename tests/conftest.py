import sys
from pathlib import Path

# tests/ holds helpers (the time-domain integrator) imported by the tests.
sys.path.insert(0, str(Path(__file__).parent))
