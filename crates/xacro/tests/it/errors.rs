//! Error reporting, recursion limits and robustness against malformed input.

use crate::common;

use std::path::Path;

use chainacc_xacro::{ErrorKind, XacroOptions, expand_str, expand_str_full};
use common::{doc, err};

#[test]
fn long_property_chains() {
    let chain = |n: usize| -> String {
        let mut body: String = (0..n)
            .map(|i| {
                format!(
                    "<xacro:property name=\"p{i}\" value=\"${{p{} + 1}}\"/>",
                    i + 1
                )
            })
            .collect();
        body.push_str(&format!(
            "<xacro:property name=\"p{n}\" value=\"0\"/><a v=\"${{p0}}\"/>"
        ));
        body
    };
    assert!(common::x(&chain(300)).contains("<a v=\"300\"/>"));
    let e = err(&chain(1000));
    assert!(e.contains("too deep property definition"), "{}", &e[..200]);
    // exponential macro expansion stops at the element budget
    let mut body = String::from("<xacro:macro name=\"m0\" params=\"\"><x/><x/></xacro:macro>");
    for i in 1..24 {
        body.push_str(&format!(
            "<xacro:macro name=\"m{i}\" params=\"\"><xacro:m{0}/><xacro:m{0}/></xacro:macro>",
            i - 1
        ));
    }
    body.push_str("<xacro:m23/>");
    assert!(err(&body).contains("exceeds"), "budget");
}

#[test]
fn recursion_is_limited() {
    let e = err(r#"<xacro:macro name="f" params=""><xacro:f/></xacro:macro><xacro:f/>"#);
    assert!(e.contains("recursive macro 'f'"), "{e}");
    let e = err(
        r#"<xacro:property name="a" value="${b}"/><xacro:property name="b" value="${a}"/><x v="${a}"/>"#,
    );
    assert!(e.contains("circular") && e.contains("a -> b -> a"), "{e}");
}

#[test]
fn error_messages_name_file_line_and_cause() {
    assert_eq!(
        err("<link/>\n<a v=\"${shoulder_offset * 2}\"/>"),
        "robot.urdf.xacro:4: undefined property 'shoulder_offset' in '${shoulder_offset * 2}'"
    );
    assert_eq!(
        err(r#"<xacro:property name="shoulder_offset" value="1"/><a v="${shoulder_ofset}"/>"#),
        "robot.urdf.xacro:3: undefined property 'shoulder_ofset' in '${shoulder_ofset}'; did you mean 'shoulder_offset'?"
    );
    assert_eq!(
        err("<xacro:macro name=\"ur_robot\" params=\"\"/>\n\n<xacro:ur_robt/>"),
        "robot.urdf.xacro:5: no macro named 'ur_robt'; did you mean 'ur_robot'?"
    );
    assert_eq!(
        err("<a v=\"$(find franka_description)\"/>"),
        "robot.urdf.xacro:3: $(find franka_description): package not found; give --package-path franka_description=DIR or set ROS_PACKAGE_PATH"
    );
    assert_eq!(
        err("<a v=\"${1 +}\"/>"),
        "robot.urdf.xacro:3: cannot evaluate '${1 +}': invalid syntax: unexpected end of expression"
    );
    assert_eq!(
        err("<a v=\"${1/0}\"/>"),
        "robot.urdf.xacro:3: cannot evaluate '${1/0}': ZeroDivisionError: division by zero"
    );
    // inside a macro: the line in the macro body plus the call chain
    let e = err(
        "<xacro:macro name=\"m\" params=\"\">\n  <a v=\"${nope}\"/>\n</xacro:macro>\n<xacro:m/>",
    );
    assert_eq!(
        e,
        "robot.urdf.xacro:4: undefined property 'nope' in '${nope}' [in macro 'm' called at robot.urdf.xacro:6]"
    );
    assert!(
        err("<a>\n  text ${\n  nope}</a>")
            .starts_with("robot.urdf.xacro:4: undefined property 'nope'")
    );
    let kind = expand_str(
        &doc("<a v=\"${x}\"/>"),
        Path::new("r.xacro"),
        &XacroOptions::default(),
    )
    .unwrap_err()
    .into_kind();
    assert!(matches!(kind, ErrorKind::UndefinedProperty { ref name, .. } if name == "x"));
}

#[test]
fn warnings_are_collected() {
    let e = expand_str_full(
        &doc(r#"${xacro.warning('careful', 1)}<xacro:property name="a" value="1" bogus="2"/>"#),
        Path::new("r.xacro"),
        &XacroOptions::default(),
    )
    .unwrap();
    assert_eq!(e.warnings.len(), 2, "{:?}", e.warnings);
    assert!(e.warnings[0].contains("warning: careful 1"));
    assert!(e.warnings[1].contains("unknown attribute(s): bogus"));
}

/// A small deterministic generator for the fuzz-style tests.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 33) as usize
    }
}

#[test]
fn an_expression_over_several_lines_is_quoted_on_one_line() {
    let e = expand_str(
        "<robot>\n<a>$(find x\ny</a>\n</robot>",
        Path::new("f.xacro"),
        &XacroOptions::default(),
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "f.xacro:2: cannot evaluate '$(find x\\ny': invalid expression: $(find x\\ny"
    );
    assert_eq!(e.line(), Some(2));
}

#[test]
fn malformed_input_gives_errors_not_panics() {
    let opts = XacroOptions::default();
    let cases = [
        "",
        "<",
        "<robot",
        "<robot>",
        "</robot>",
        "<robot><a></robot>",
        "<robot>&nope;</robot>",
        "<xacro:macro/>",
        "<robot><xacro:macro/></robot>",
        "<robot><xacro:insert_block/></robot>",
        // an unclosed `$(` in text content quotes the text after it, newlines included (found
        // by the fuzz target): the message escapes them
        "<robot>\n<a>$(find x\ny</a>\n</robot>",
        "<robot><xacro:insert_block name=\"x\"/></robot>",
        "<robot><xacro:if/></robot>",
        "<robot><xacro:property/></robot>",
        "<robot><xacro:property name=\"1x\" value=\"1\"/></robot>",
        "<robot a=\"${\"/>",
        "<robot a=\"${)}\"/>",
        "<robot a=\"$(\"/>",
        "<robot a=\"$()\"/>",
        "<robot a=\"$(arg)\"/>",
        "<robot a=\"$(find)\"/>",
        "<robot a=\"$$\"/>",
        "<robot a=\"${'\\x'}\"/>",
        "<robot a=\"${[1,2][3:1:0]}\"/>",
        "<robot a=\"${'a'*-1}\"/>",
        "<robot a=\"${{}}\"/>",
        "<robot a=\"${__import__('os')}\"/>",
        "<robot a=\"$(eval __import__)\"/>",
        "<robot><xacro:element/></robot>",
        "<robot><xacro:element xacro:name=\"\"/></robot>",
        "<robot><xacro:attribute name=\"\" value=\"\"/></robot>",
        "<robot><xacro:call/></robot>",
        "<robot><xacro:include/></robot>",
        "<robot><xacro:include filename=\"/\"/></robot>",
        "<robot><xacro:arg name=\"a\"/></robot>",
        "<robot><xacro:macro name=\"a.b\"/></robot>",
        "<robot><xacro:macro name=\"call\"/></robot>",
        "<robot><xacro:p.q/></robot>",
        "<robot a=\"${xacro.load_yaml('/nonexistent.yaml')}\"/>",
        "<robot a=\"${xacro.fatal('stop')}\"/>",
        "<robot a=\"${'%d' % 'x'}\"/>",
        "<robot a=\"${'{0}'.format()}\"/>",
        "<robot a=\"${1e999}\"/>",
    ];
    for c in cases {
        if let Err(e) = expand_str(c, Path::new("f.xacro"), &opts) {
            assert!(!e.to_string().contains("panicked"), "{c}: {e}");
            assert!(!e.to_string().contains('\n'), "{c}: multi-line error {e}");
        }
    }
    // random mutations of a real description
    let data = common::data_dir();
    let text =
        std::fs::read_to_string(data.join("ur_description/urdf/inc/ur_common.xacro")).unwrap();
    let bytes = text.as_bytes();
    let mut rng = Lcg(42);
    let alphabet = b"<>/=\"'${}()[]:*^|.,+-0123456789 abcxyz_";
    for _ in 0..300 {
        let mut m = bytes.to_vec();
        for _ in 0..1 + rng.next() % 4 {
            let pos = rng.next() % m.len();
            match rng.next() % 3 {
                0 => m[pos] = alphabet[rng.next() % alphabet.len()],
                1 => {
                    m.remove(pos);
                }
                _ => m.truncate(pos),
            }
        }
        let mutated = String::from_utf8_lossy(&m);
        let wrapped = mutated.replace("</robot>", "<xacro:read_model_data joint_limits_parameters_file=\"a\" kinematics_parameters_file=\"b\" physical_parameters_file=\"c\" visual_parameters_file=\"d\" force_abs_paths=\"0\"/></robot>");
        for input in [mutated.as_ref(), wrapped.as_str()] {
            if let Err(e) = expand_str(input, Path::new("fuzz.xacro"), &opts) {
                assert!(!e.to_string().contains("panicked"), "{e}");
                assert!(!e.to_string().contains('\n'), "multi-line error {e}");
                assert!(!e.message().contains('\n'), "multi-line message {e}");
            }
        }
    }
}
