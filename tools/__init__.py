"""Development tools beside the package, not shipped with it: the soak harness (``tools/soak``).

They drive the installed package the way a user's show does (its devices, the live app, the
take recorder) and add what only a test bench needs: tmpfs disks and private mount namespaces,
real-time scheduling, fault injection, a pause watcher. Run them from a checkout
(``scripts/soak.py``); the wheel holds ``puppeteer/`` only.
"""
