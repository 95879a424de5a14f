"""``python -m sloshshaper`` is the same as the ``sloshshaper`` console script."""

from sloshshaper.cli import console_main

if __name__ == "__main__":  # importing this module (e.g. a doctest collector) must not run and exit
    console_main()
