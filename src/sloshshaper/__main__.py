"""``python -m sloshshaper`` is the same as the ``sloshshaper`` console script."""

from sloshshaper.cli import console_main

console_main()
