//! Finding where a key sits in a design file, so that messages about values (which serde_yaml no
//! longer places once parsed) can still name a line and column.

/// 1-based line and column of the dotted `key` (e.g. `hardpoints.upper_ball`, `wheel.center[2]`) in
/// block-style YAML. Falls back to the deepest enclosing key found; `None` when not even the first
/// component is found.
pub fn locate(source: &str, key: &str) -> Option<(usize, usize)> {
    let path: Vec<&str> = key.split('.').map(|k| k.split('[').next().unwrap_or(k)).filter(|k| !k.is_empty()).collect();
    if path.is_empty() {
        return None;
    }
    let mut stack: Vec<(usize, &str)> = Vec::new();
    let mut best: Option<(usize, (usize, usize))> = None;
    for (n, line) in source.lines().enumerate() {
        let text = line.split(" #").next().unwrap_or(line);
        let trimmed = text.trim_start();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let indent = text.len() - trimmed.len();
        let Some(name) = key_of(trimmed) else {
            continue;
        };
        while stack.last().is_some_and(|&(i, _)| i >= indent) {
            stack.pop();
        }
        stack.push((indent, name));
        let depth = matching_depth(&stack, &path);
        if depth == stack.len() && best.is_none_or(|(d, _)| depth > d) {
            let mut pos = (n + 1, indent + 1);
            let mut depth = depth;
            // Flow mappings on the same line: `travel: { bump: 30, droop: 30 }`.
            while depth < path.len() {
                match find_flow_key(text, path[depth]) {
                    Some(col) => {
                        pos = (n + 1, col + 1);
                        depth += 1;
                    }
                    None => break,
                }
            }
            best = Some((depth, pos));
            if depth == path.len() {
                break;
            }
        }
    }
    best.map(|(_, pos)| pos)
}

fn key_of(trimmed: &str) -> Option<&str> {
    let body = trimmed.strip_prefix("- ").unwrap_or(trimmed);
    let end = body.find(':')?;
    let name = body[..end].trim().trim_matches(|c| c == '"' || c == '\'');
    let ok = !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    ok.then_some(name)
}

fn matching_depth(stack: &[(usize, &str)], path: &[&str]) -> usize {
    stack.iter().zip(path).take_while(|((_, a), b)| a == *b).count()
}

fn find_flow_key(line: &str, key: &str) -> Option<usize> {
    let brace = line.find('{')?;
    let mut from = brace;
    while let Some(i) = line[from..].find(key) {
        let at = from + i;
        let before = line[..at].trim_end().chars().last();
        let after = line[at + key.len()..].trim_start().chars().next();
        if matches!(before, Some('{') | Some(',')) && after == Some(':') {
            return Some(at);
        }
        from = at + key.len();
    }
    None
}

#[cfg(test)]
mod tests {
    use super::locate;

    const SRC: &str = "name: x\nhardpoints:\n  upper_front: [1, 2, 3]\n  upper_ball: [0, 0, 0]\nwheel:\n  center: [0, 1, 2]\ntravel: { bump: 30, droop: 30 }\n";

    #[test]
    fn finds_nested_and_flow_keys() {
        assert_eq!(locate(SRC, "hardpoints.upper_ball"), Some((4, 3)));
        assert_eq!(locate(SRC, "wheel.center[2]"), Some((6, 3)));
        assert_eq!(locate(SRC, "travel.droop"), Some((7, 21)));
        assert_eq!(locate(SRC, "hardpoints.lower_ball"), Some((2, 1)));
        assert_eq!(locate(SRC, "vehicle"), None);
    }
}
