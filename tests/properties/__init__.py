"""Property tests (hypothesis) of the mechanics: bounds, exact surface, robust and unknown loads."""
