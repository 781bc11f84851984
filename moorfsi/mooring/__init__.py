"""Mooring lines: elastic catenary statics (``catenary``), quasi-static systems
(``system``), ANCF cable dynamics (``cable``, ``dynamics``), Morison loads (``morison``),
seabed contact (``seabed``) and MoorDyn v2 input files (``moordyn_input``)."""
