//! `editors/`: the VS Code extension's manifest names files that exist, and the TextMate
//! grammar highlights exactly the language's keywords and types.

use serde_json::Value;
use std::path::Path;

fn read_json(rel: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{rel}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// The words of a `\b(a|b|c)\b` pattern.
fn words(pattern: &str) -> Vec<String> {
    let inner = pattern.split_once('(').unwrap().1;
    let inner = inner.split_once(')').unwrap().0;
    let mut w: Vec<String> = inner.split('|').map(str::to_string).collect();
    w.sort();
    w
}

#[test]
fn the_extension_names_its_files() {
    let pkg = read_json("editors/vscode/package.json");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("editors/vscode");
    assert!(dir.join(pkg["main"].as_str().unwrap()).is_file());
    let lang = &pkg["contributes"]["languages"][0];
    assert_eq!(lang["extensions"][0], ".shade");
    assert!(dir.join(lang["configuration"].as_str().unwrap()).is_file());
    let grammar = &pkg["contributes"]["grammars"][0];
    assert!(dir.join(grammar["path"].as_str().unwrap()).is_file());
    let g = read_json("editors/vscode/syntaxes/shade.tmLanguage.json");
    assert_eq!(g["scopeName"], grammar["scopeName"]);
    read_json("editors/vscode/language-configuration.json");
    let js = std::fs::read_to_string(dir.join("extension.js")).unwrap();
    assert!(js.contains("const args = [\"lsp\"]"), "{js}");
}

#[test]
fn the_grammar_knows_the_keywords_and_types() {
    let g = read_json("editors/vscode/syntaxes/shade.tmLanguage.json");
    let repo = &g["repository"];
    let mut keywords = words(repo["keywords"]["patterns"][0]["match"].as_str().unwrap());
    keywords.extend(words(repo["booleans"]["match"].as_str().unwrap()));
    keywords.sort();
    let mut expected: Vec<String> = shadetree::lang::KEYWORDS
        .iter()
        .map(|k| k.to_string())
        .collect();
    expected.sort();
    assert_eq!(keywords, expected);
    let types = words(repo["types"]["match"].as_str().unwrap());
    for t in &types {
        assert!(
            shadetree::types::Type::from_keyword(t).is_some(),
            "`{t}` is not a type"
        );
    }
    assert_eq!(types.len(), 8);
}
