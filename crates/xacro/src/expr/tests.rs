//! Evaluator tests: Python semantics of the expression subset.

use std::collections::HashMap;
use std::path::Path;

use super::EvalError;
use super::eval::eval;
use super::host::{Host, Scope};
use super::parser::{BinOp, Expr, UnOp, parse};
use super::value::Value;

/// A host with a fixed set of variables.
struct Vars(HashMap<String, Value>);

impl Host for Vars {
    fn lookup(&mut self, name: &str) -> Result<Option<Value>, EvalError> {
        Ok(self.0.get(name).cloned())
    }
    fn namespace_get(&mut self, _: usize, _: &str) -> Result<Option<Value>, EvalError> {
        Ok(None)
    }
    fn call(
        &mut self,
        _: &'static str,
        _: &[Value],
        _: &[(String, Value)],
    ) -> Result<Option<Value>, EvalError> {
        Ok(None)
    }
    fn scope(&self) -> Scope {
        Scope::Xacro
    }
}

fn vars() -> Vars {
    let yaml = "kinematics:\n  shoulder: {x: 0.1, z: 0.1625, roll: !degrees 90}\n  list: [1, 2.5, three]\nname: ur5e\n";
    let config = crate::yaml::load(yaml, Path::new("k.yaml")).unwrap();
    let mut m = HashMap::new();
    m.insert("config".to_string(), config);
    m.insert("prefix".to_string(), Value::str("left_"));
    m.insert("empty".to_string(), Value::str(""));
    m.insert("n".to_string(), Value::Int(7));
    m.insert("xyz".to_string(), Value::str("0 0 -191.5e-3"));
    Vars(m)
}

fn ev(src: &str) -> Result<Value, EvalError> {
    eval(&parse(src)?, &mut vars())
}

/// `str()` of the result, or `error: ...`.
fn s(src: &str) -> String {
    match ev(src) {
        Ok(v) => v.to_py_str(),
        Err(e) => format!("error: {e}"),
    }
}

#[test]
fn arithmetic_follows_python() {
    let cases = [
        ("7/2", "3.5"),
        ("7//2", "3"),
        ("-7//2", "-4"),
        ("-7 % 3", "2"),
        ("7.5 // 2", "3.0"),
        ("2**-1", "0.5"),
        ("2**10", "1024"),
        ("-2**2", "-4"),
        ("2**3**2", "512"),
        ("(-8) ** (1/3) if False else 1", "1"),
        ("1 + 2 * 3 - 4 / 2", "5.0"),
        ("10 - 2 - 3", "5"),
        ("4/2", "2.0"),
        ("0.1 + 0.2", "0.30000000000000004"),
        ("1e-5", "1e-05"),
        ("1.5e16", "1.5e+16"),
        ("3 * 0.1", "0.30000000000000004"),
        ("True + True", "2"),
        ("-n", "-7"),
        ("+n", "7"),
        ("~5", "-6"),
        ("5 & 3 | 8 ^ 1", "9"),
        ("1 << 4 >> 2", "4"),
        ("0x1f + 0o17 + 0b11", "49"),
        ("1_000 * 2", "2000"),
    ];
    for (src, want) in cases {
        assert_eq!(s(src), want, "{src}");
    }
}

#[test]
fn math_and_builtins() {
    let cases = [
        ("radians(180)", "3.141592653589793"),
        ("degrees(pi)", "180.0"),
        ("pi/2", "1.5707963267948966"),
        ("math.pi", "3.141592653589793"),
        ("math.sqrt(2)", "1.4142135623730951"),
        ("math.atan2(1, 1)", "0.7853981633974483"),
        ("math.pow(2, 3)", "8.0"),
        ("math.fabs(-2)", "2.0"),
        ("math.floor(-2.5)", "-3"),
        ("math.ceil(2.1)", "3"),
        ("math.log(math.e)", "1.0"),
        ("math.log(8, 2)", "3.0"),
        ("math.exp(0)", "1.0"),
        (
            "sin(0) + cos(0) + tan(0) + asin(0) + acos(1) + atan(0)",
            "1.0",
        ),
        ("abs(-3)", "3"),
        ("abs(-2.5)", "2.5"),
        ("min(3, 1, 2)", "1"),
        ("max([1, 5.5, 2])", "5.5"),
        ("float('1.5') + float(2)", "3.5"),
        ("int('42') + int(3.9) + int(-3.9)", "42"),
        ("str(0.1) + str(2) + str(True)", "0.12True"),
        ("bool(0), bool('x')", "(False, True)"),
        ("len('abc') + len([1, 2]) + len({'a': 1})", "6"),
        ("round(2.5), round(3.5), round(-0.5)", "(2, 4, 0)"),
        ("round(2.675, 2)", "2.67"),
        ("round(1.23456, 3)", "1.235"),
        ("sorted([3, 1, 2])", "[1, 2, 3]"),
        ("list(range(3))", "[0, 1, 2]"),
        ("sum([1, 2, 3.5])", "6.5"),
        ("list(map(float, xyz.split()))", "[0.0, 0.0, -0.1915]"),
        ("xacro.tokenize('a, b;c')", "['a', 'b', 'c']"),
        ("python.abs(-1)", "1"),
    ];
    for (src, want) in cases {
        assert_eq!(s(src), want, "{src}");
    }
}

#[test]
fn strings_logic_and_collections() {
    let cases = [
        ("'a' + 'b'", "ab"),
        ("'ab' * 3", "ababab"),
        ("prefix + 'base'", "left_base"),
        ("prefix + '_' if prefix else ''", "left__"),
        ("empty + '_' if empty else 'none'", "none"),
        ("'' if empty == '' else empty + '_'", ""),
        ("1 if n > 5 else 2", "1"),
        ("'x' in 'xyz'", "True"),
        ("2 in [1, 2]", "True"),
        ("'kinematics' in config", "True"),
        ("'foo' not in config", "True"),
        ("not n", "False"),
        ("n and 'yes'", "yes"),
        ("0 or 'fallback'", "fallback"),
        ("1 < n <= 7 != 8", "True"),
        ("None is None", "True"),
        ("n is not None", "True"),
        ("xyz.split(' ')[2]", "-191.5e-3"),
        (
            "'abc'[-1] + 'abcdef'[1:4] + 'abcdef'[::2] + 'abc'[::-1]",
            "cbcdacecba",
        ),
        ("[1, 2, 3, 4][1:]", "[2, 3, 4]"),
        ("[1, 2, 3][-2]", "2"),
        ("(1, 2)[0]", "1"),
        ("{'a': 1, 'b': [2]}['b'][0]", "2"),
        ("[1, 'a', 2.0, None, True]", "[1, 'a', 2.0, None, True]"),
        ("{'k': 0.5}", "{'k': 0.5}"),
        ("'A_b'.lower() + 'x'.upper() + '  s  '.strip()", "a_bXs"),
        ("'a.b.c'.replace('.', '/')", "a/b/c"),
        ("'link'.startswith('li') and 'link'.endswith('nk')", "True"),
        ("'-'.join(['a', 'b'])", "a-b"),
        ("'%s_%03d' % ('j', 7)", "j_007"),
        ("'{}/{:.2f}'.format('a', 0.125)", "a/0.12"),
        ("{'a': 1}.get('b', 5)", "5"),
        ("sorted({'b': 1, 'a': 2}.keys())", "['a', 'b']"),
    ];
    for (src, want) in cases {
        assert_eq!(s(src), want, "{src}");
    }
}

#[test]
fn yaml_indexing_and_attribute_access() {
    assert_eq!(s("config['kinematics']['shoulder']['z']"), "0.1625");
    assert_eq!(s("config.kinematics.shoulder.x * 2"), "0.2");
    assert_eq!(
        s("config['kinematics']['shoulder']['roll']"),
        "1.5707963267948966"
    );
    assert_eq!(s("config.kinematics.list[2]"), "three");
    assert_eq!(s("config.name"), "ur5e");
    assert!(s("config['missing']").contains("KeyError"));
    assert!(s("config.missing").contains("no key 'missing'"));
    assert!(s("{'a': 1}.a").contains("AttributeError"));
}

#[test]
fn errors_are_reported_not_panics() {
    assert!(
        matches!(ev("undefined_name + 1"), Err(EvalError::Undefined(n)) if n == "undefined_name")
    );
    let bad = [
        "1/0",
        "1//0",
        "1%0",
        "0**-1",
        "'a' + 1",
        "[1][5]",
        "'abc'[10]",
        "len(5)",
        "int('x')",
        "float('y')",
        "math.sqrt(-1)",
        "math.log(0)",
        "math.acos(2)",
        "10**400",
        "10.0**400",
        "(-8.0)**0.5",
        "9223372036854775807 + 1",
        "'a' < 1",
        "min()",
        "None + 1",
        "n()",
        "n.x",
        "range(10**9)",
        "'x' * 10**9",
        "[1, 2",
        "1 +",
        "a b",
        "{'a': 1}[[1]]",
        "math.nope(1)",
        "xacro.load_yaml('f')",
        "int('1e3')",
        "round(1e308 * 10)",
        "math.floor(float('nan'))",
    ];
    for src in bad {
        assert!(ev(src).is_err(), "{src} should fail");
    }
}

#[test]
fn floats_print_like_python_repr() {
    let cases = [
        ("0.1", "0.1"),
        ("1/3", "0.3333333333333333"),
        ("2.0", "2.0"),
        ("1e22", "1e+22"),
        ("123456789012345.6", "123456789012345.6"),
        ("1e16", "1e+16"),
        ("0.0001", "0.0001"),
        ("0.00012", "0.00012"),
        ("-0.0", "-0.0"),
        ("float('inf')", "inf"),
        ("-math.inf", "-inf"),
        ("1.570796327", "1.570796327"),
        ("-2.044881182297852e-11", "-2.044881182297852e-11"),
        ("0.09959999999999999", "0.0996"),
    ];
    for (src, want) in cases {
        assert_eq!(s(src), want, "{src}");
    }
}

// ---- parser ----

#[test]
fn precedence_follows_python() {
    // -2**2 == -(2**2); 2**-1 parses the exponent as a unary expression
    assert_eq!(
        parse("-2**2").unwrap(),
        Expr::Unary(
            UnOp::Neg,
            Box::new(Expr::Binary(
                BinOp::Pow,
                Box::new(Expr::Int(2)),
                Box::new(Expr::Int(2))
            ))
        )
    );
    assert!(matches!(
        parse("2**-1").unwrap(),
        Expr::Binary(BinOp::Pow, _, _)
    ));
    assert!(matches!(
        parse("a if b else c").unwrap(),
        Expr::IfElse { .. }
    ));
    assert!(matches!(parse("x not in y").unwrap(), Expr::Compare(_, _)));
    assert!(matches!(parse("a[1:2]").unwrap(), Expr::Slice(_, _)));
    assert!(matches!(parse("f(1, k=2)").unwrap(), Expr::Call(_, _, _)));
}

#[test]
fn malformed_expressions_are_errors() {
    let deep = "(".repeat(500) + &")".repeat(500);
    let long_sum = "1+".repeat(5000) + "1";
    for src in [
        "",
        "1 +",
        "(1",
        "[1,",
        "{1}",
        "a if b",
        "f(",
        "a[",
        "a.",
        "1 2",
        ")",
        "lambda x: x",
        "[x for x in y]",
        "a[::1::]",
        &deep,
        "not",
        "- - -",
        "f(a=1, 2)",
        &long_sum,
    ] {
        assert!(parse(src).is_err(), "{src}");
    }
}
