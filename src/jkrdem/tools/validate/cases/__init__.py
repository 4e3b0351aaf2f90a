"""The validation case families, one module each; each case is ``function(quick) -> CaseResult``
(registry.py lists them). _setup.py holds the shared material and drivers."""
