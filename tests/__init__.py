"""The test suite of motioncone: a package, so modules share tests.helpers."""
