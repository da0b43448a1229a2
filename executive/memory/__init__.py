"""The life-long task library: demonstrations, executions, versioned diagrams, in one SQLite file.

Nothing is lost: every step is its own committed transaction, undo keeps what it withdrew, every
diagram save is a new version. The file layout is described in docs/library_format.md.
"""

from executive.memory.diagrams import DIAGRAM_KINDS
from executive.memory.library import LISTING_KINDS, Library
from executive.memory.location import default_directory
from executive.memory.models import Record, RecordInfo
from executive.memory.records import RECORD_KINDS
from executive.memory.schema import FILENAME, SCHEMA_VERSION
from executive.memory.store import CorruptLibrary, LibraryError, LibraryUnavailable, ReadOnlyLibrary

__all__ = ["Library", "Record", "RecordInfo", "RECORD_KINDS", "DIAGRAM_KINDS", "LISTING_KINDS",
           "FILENAME", "SCHEMA_VERSION", "default_directory", "CorruptLibrary", "LibraryError",
           "LibraryUnavailable", "ReadOnlyLibrary"]
