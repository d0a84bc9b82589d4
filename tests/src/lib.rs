//! End-to-end accuracy suite (see `tests/`).
