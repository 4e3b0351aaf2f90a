"""``python -m jkrdem`` — the same as the ``jkrdem`` command."""
import sys

from .cli import main

sys.exit(main())
