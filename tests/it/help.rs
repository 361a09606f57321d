//! Help texts a newcomer reads: every example fits an 80-column terminal whole, or continues with
//! a shell line continuation, never wrapped in the middle of an argument.

use std::process::Command;

fn help(cmd: &str) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_wishbone")).args([cmd, "--help"]).env("COLUMNS", "80").output().unwrap();
    assert!(o.status.success(), "{cmd} --help");
    String::from_utf8(o.stdout).unwrap()
}

#[test]
fn examples_never_wrap_mid_argument() {
    let top = String::from_utf8(Command::new(env!("CARGO_BIN_EXE_wishbone")).arg("--help").output().unwrap().stdout).unwrap();
    let commands: Vec<String> = top
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter(|l| !l.starts_with("   "))
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .filter(|c| c != "help")
        .collect();
    assert!(commands.len() >= 8, "{commands:?}");
    for cmd in commands {
        let text = help(&cmd);
        let examples: Vec<&str> =
            text.lines().skip_while(|l| !l.starts_with("Example")).skip(1).take_while(|l| l.starts_with("  ")).collect();
        assert!(!examples.is_empty(), "{cmd} --help has no examples");
        let mut continued = false;
        for line in examples {
            assert!(line.chars().count() <= 80, "{cmd}: `{line}` is wider than 80 columns");
            if continued {
                assert!(line.starts_with("      "), "{cmd}: a continuation is indented: `{line}`");
            } else {
                assert!(line.starts_with("  wishbone "), "{cmd}: `{line}` is a wrapped piece of an example");
            }
            continued = line.ends_with(" \\");
        }
        assert!(!continued, "{cmd}: the last example ends in a continuation");
    }
}
