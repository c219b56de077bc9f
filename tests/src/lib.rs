//! Cross-crate tests of the toolkit; the tests themselves live in `tests/tests/`.
