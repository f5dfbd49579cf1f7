import sys

from carriage.cli import run

from .cli import main

sys.exit(run(main))
