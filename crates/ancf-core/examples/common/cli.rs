//! Command-line helpers shared by the examples (`#[path = "common/cli.rs"] mod cli;`).

#![allow(dead_code)] // each example uses its part

/// The value after `flag`, if given.
pub fn arg(args: &[String], flag: &str) -> Option<String> {
    args.iter()
        .position(|a| a == flag)
        .and_then(|i| args.get(i + 1))
        .cloned()
}

/// The comma-separated list after `flag` (else `default`), each item through `f`.
pub fn parse_list<T>(args: &[String], flag: &str, default: &str, f: impl Fn(&str) -> T) -> Vec<T> {
    arg(args, flag)
        .as_deref()
        .unwrap_or(default)
        .split(',')
        .map(f)
        .collect()
}
