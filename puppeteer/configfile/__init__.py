"""The one reader of TOML files (configs, mappings, device profiles, shows): bad files are one line.

Performers and riggers edit these files by hand, sometimes during a show, so a file that is
truncated, binary, empty, huge, misspelt or of the wrong shape must never become a traceback.
Every loader reads through ``read`` (or ``parse`` for text it already holds) and validates
through ``Table``; every problem is a ``ConfigError`` (a UserError) of one line::

    FILE:LINE:COL: what is wrong

LINE:COL is where tomllib stopped for syntax errors, and the position of the key (or of its
table's header) for everything found after parsing. The position comes from a light scan of the
source text (``Positions``): best effort, but the message always names the file and the dotted
key path (``muscle.zygomatic_major_right.rs``; arrays of tables count from 1: ``device[2].url``).
Errors about the file as a whole (cannot read it, too big) name the file alone. The format is
documented in docs/config-errors.md.
"""

from puppeteer.configfile.conform import MAX_COUNT, conform
from puppeteer.configfile.document import Document, Table
from puppeteer.configfile.messages import ConfigError, check_number, describe, dotted, kind_of
from puppeteer.configfile.positions import Positions
from puppeteer.configfile.reader import MAX_BYTES, parse, read

__all__ = ["MAX_BYTES", "MAX_COUNT", "ConfigError", "Document", "Positions", "Table", "check_number", "conform",
           "describe", "dotted", "kind_of", "parse", "read"]
