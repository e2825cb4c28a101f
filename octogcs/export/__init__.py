"""MAVLink-native logs: tlogs written live beside the MCAP, or exported from it."""

from .tlog import TlogExport, TlogWriter, export_tlog, pack_frame

__all__ = ["TlogExport", "TlogWriter", "export_tlog", "pack_frame"]
