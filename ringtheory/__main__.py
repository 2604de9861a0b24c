"""``python -m ringtheory`` is the same as the ``ringtheory`` console script."""
from ringtheory.cli import main

raise SystemExit(main())
