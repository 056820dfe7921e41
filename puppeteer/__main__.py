"""Allow ``python -m puppeteer``."""

from puppeteer.cli.main import main

raise SystemExit(main())
