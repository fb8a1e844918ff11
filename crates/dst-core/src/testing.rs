//! Test support for this crate and the crates above it (feature `proptest`,
//! the property-testing kit): checks their test suites share.

/// Walks `e`'s `source()` chain and checks that no message repeats the text of
/// its cause, so a report that prints every cause shows each once (and that
/// the chain is not deeper than 16, a cycle).
///
/// # Panics
///
/// If a message contains the text of its cause, or if the chain is deeper than
/// 16 — that is the check.
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::testing::assert_each_cause_once;
/// let e = std::io::Error::other("disk full");
/// assert_each_cause_once(&e);
/// ```
pub fn assert_each_cause_once(e: &dyn std::error::Error) {
    let mut msg = e.to_string();
    let mut cause = e.source();
    let mut depth = 0;
    while let Some(c) = cause {
        let text = c.to_string();
        assert!(!msg.contains(&text), "{msg:?} repeats its cause {text:?}");
        msg = text;
        cause = c.source();
        depth += 1;
    }
    assert!(depth < 16, "cause chain too deep");
}
