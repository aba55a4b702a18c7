"""Build and test infrastructure of the repository, not part of the library's API.

- ``registry``: the FMUs of a build (``<build>/fmus.json``, written by ``add_fmu()``): the
  Makefile's FMU list (``python -m t4ws.devtools.registry names build``) and the tests'.
- ``platforms``: the FMUs' binaries per platform, ``fmu_run`` scripts and win64 under Wine
  (``make cross-check``, fmu_test/test_win64.py).
"""
