"""``python -m mosaic_spec.cli``: the same as the ``mosaic`` command."""

from mosaic_spec.cli import main

main()
