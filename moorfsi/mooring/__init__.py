"""Mooring lines: elastic catenary statics (``catenary``), quasi-static systems
(``system``)."""
