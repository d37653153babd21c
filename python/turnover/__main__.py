"""`python -m turnover` is the `turnover` command."""

from turnover.cli import main

main()
