//! Feature tests of the expander on small documents.

use crate::common;

use std::path::Path;

use chainacc_xacro::{XacroOptions, expand_file, expand_str};
use common::{err, run_with, x, x_with};

#[test]
fn properties() {
    assert_eq!(
        x(
            r#"<xacro:property name="a" value="2"/><xacro:property name="b" value="${a*3}"/><link name="l${b}"/>"#
        ),
        r#"<link name="l6"/>"#
    );
    // lazy evaluation: b may refer to a defined later
    assert_eq!(
        x(
            r#"<xacro:property name="b" value="${a + 0.5}"/><xacro:property name="a" value="1"/><link name="${b}"/>"#
        ),
        r#"<link name="1.5"/>"#
    );
    assert!(
        err(r#"<xacro:property name="b" value="${a}" lazy_eval="false"/>"#)
            .contains("undefined property 'a'")
    );
    assert_eq!(
        x(
            r#"<xacro:property name="c" default="5"/><xacro:property name="c" default="6"/><link name="${c}"/>"#
        ),
        r#"<link name="5"/>"#
    );
    assert_eq!(
        x(r#"<xacro:property name="s" value="'0 0 1'"/><axis xyz="${s}"/>"#),
        r#"<axis xyz="0 0 1"/>"#
    );
    assert_eq!(
        x(
            r#"<xacro:property name="t" value="true"/><xacro:property name="f" value="1e-5"/><a b="${t}" c="${f}" d="${7/2}" e="${7//2}"/>"#
        ),
        r#"<a b="True" c="1e-05" d="3.5" e="3"/>"#
    );
    assert_eq!(
        x(
            r#"<xacro:property name="blk"><origin xyz="1 2 3"/><axis xyz="0 0 1"/></xacro:property><joint name="j"><xacro:insert_block name="blk"/></joint>"#
        ),
        "<joint name=\"j\">\n<origin xyz=\"1 2 3\"/>\n<axis xyz=\"0 0 1\"/>\n</joint>"
    );
    assert_eq!(
        x(
            r#"<xacro:property name="v" value="1"/><xacro:property name="v" remove="true"/><xacro:property name="v" default="2"/><a v="${v}"/>"#
        ),
        r#"<a v="2"/>"#
    );
    assert_eq!(
        x(r#"<a v="${1}${2}" w="x ${1/2} $${y} $$(z)"/>"#),
        r#"<a v="12" w="x 0.5 ${y} $(z)"/>"#
    );
}

#[test]
fn property_scopes() {
    let body = r#"
      <xacro:macro name="setter" params="v">
        <xacro:property name="local" value="${v}"/>
        <xacro:property name="from_macro" value="${v * 2}" scope="parent"/>
        <xacro:inner/>
      </xacro:macro>
      <xacro:macro name="inner" params="">
        <xacro:property name="deep" value="${local + 1}" scope="global"/>
      </xacro:macro>
      <xacro:setter v="3"/>
      <a p="${from_macro}" g="${deep}"/>"#;
    assert_eq!(x(body), r#"<a g="4" p="6"/>"#);
    assert!(err(&format!("{body}<b v=\"${{local}}\"/>")).contains("undefined property 'local'"));
}

#[test]
fn args() {
    let body = r#"<xacro:arg name="n" default="5"/><xacro:arg name="m" default="$(arg n)_x"/><a n="$(arg n)" m="$(arg m)" x="${xacro.arg('n')}"/>"#;
    assert_eq!(x(body), r#"<a m="5_x" n="5" x="5"/>"#);
    let opts = XacroOptions::default().arg("n", "7");
    assert_eq!(x_with(body, &opts), r#"<a m="7_x" n="7" x="7"/>"#);
    assert_eq!(
        x(
            r#"<xacro:arg name="n" default="4"/><a v="$(eval n * 2)" w="$(eval n + 0.5)" t="$(eval true)"/>"#
        ),
        r#"<a t="True" v="8" w="4.5"/>"#
    );
    // like Python xacro, $(...) ends at the first ')', so function calls do not fit in $(eval)
    assert!(err(r#"<a v="$(eval max(1, 2))"/>"#).contains("cannot evaluate"));
    assert_eq!(
        err(r#"<a n="$(arg nn)"/>"#),
        "robot.urdf.xacro:3: undefined arg 'nn' in '$(arg nn)'; give nn:=VALUE"
    );
    assert!(
        err(r#"<xacro:arg name="nn" default="1"/><a n="$(arg n)"/>"#)
            .contains("did you mean 'nn'?")
    );
}

#[test]
fn macros_defaults_forwarding_and_blocks() {
    let body = r#"
      <xacro:property name="outer" value="from_outer"/>
      <xacro:macro name="m" params="name a:=1 b:=^ c:=^|dflt d:='x y' *origin **rest">
        <link name="${name}" a="${a}" b="${b}" c="${c}" d="${d}">
          <xacro:insert_block name="origin"/>
          <xacro:insert_block name="rest"/>
        </link>
      </xacro:macro>
      <xacro:property name="b" value="B"/>
      <xacro:m name="l1" a="${2 * 3}">
        <origin xyz="0 0 ${outer == 'from_outer'}"/>
        <rest><visual/><collision/></rest>
      </xacro:m>"#;
    assert_eq!(
        x(body),
        "<link a=\"6\" b=\"B\" c=\"dflt\" d=\"x y\" name=\"l1\">\n<origin xyz=\"0 0 True\"/>\n<visual/>\n<collision/>\n</link>"
    );
    assert!(
        err(r#"<xacro:macro name="m" params="a"/><xacro:m b="1"/>"#)
            .contains("macro 'm': unknown parameter 'b'")
    );
    assert!(
        err(r#"<xacro:macro name="m" params="a b"/><xacro:m/>"#)
            .contains("missing parameter(s) 'a', 'b'")
    );
    assert!(err(r#"<xacro:macro name="m" params="*o"/><xacro:m/>"#).contains("not enough blocks"));
    assert!(
        err(r#"<xacro:macro name="m" params=""/><xacro:m><x/></xacro:m>"#)
            .contains("unused block 'x'")
    );
    assert!(
        err(r#"<xacro:macro name="m" params="q:=^"/><xacro:m/>"#)
            .contains("undefined property to forward: 'q'")
    );
}

#[test]
fn nested_and_local_macros() {
    let body = r#"
      <xacro:macro name="leg" params="side reflect">
        <xacro:macro name="part" params="n">
          <link name="${side}_${n}" y="${0.1 * reflect}"/>
        </xacro:macro>
        <xacro:part n="upper"/>
        <xacro:part n="lower"/>
      </xacro:macro>
      <xacro:leg side="left" reflect="1"/>
      <xacro:leg side="right" reflect="-1"/>
      <xacro:call macro="${'le' + 'g'}" side="mid" reflect="0"/>"#;
    assert_eq!(
        x(body),
        [
            r#"<link name="left_upper" y="0.1"/>"#,
            r#"<link name="left_lower" y="0.1"/>"#,
            r#"<link name="right_upper" y="-0.1"/>"#,
            r#"<link name="right_lower" y="-0.1"/>"#,
            r#"<link name="mid_upper" y="0.0"/>"#,
            r#"<link name="mid_lower" y="0.0"/>"#,
        ]
        .join("\n")
    );
    // the local macro is not visible outside
    assert!(err(&format!("{body}<xacro:part n=\"x\"/>")).contains("no macro named 'part'"));
}

#[test]
fn bounded_recursion_works() {
    let out = x(
        r#"<xacro:macro name="f" params="n"><xacro:if value="${n > 0}"><x n="${n}"/><xacro:f n="${n-1}"/></xacro:if></xacro:macro><xacro:f n="3"/>"#,
    );
    assert_eq!(out, "<x n=\"3\"/>\n<x n=\"2\"/>\n<x n=\"1\"/>");
}

#[test]
fn conditionals() {
    for (v, keep) in [
        ("true", true),
        ("True", true),
        ("1", true),
        ("false", false),
        ("0", false),
        ("${1 &lt; 2}", true),
        ("${'a' in 'abc'}", true),
        ("${[]}", false),
    ] {
        let out = x(&format!(
            r#"<xacro:if value="{v}"><yes/></xacro:if><xacro:unless value="{v}"><no/></xacro:unless>"#
        ));
        assert_eq!(out, if keep { "<yes/>" } else { "<no/>" }, "value={v}");
    }
    let e = err(r#"<xacro:if value="maybe"><x/></xacro:if>"#);
    assert_eq!(
        e,
        "robot.urdf.xacro:3: xacro:if value 'maybe' evaluated to 'maybe', which is not a boolean"
    );
    assert!(err(r#"<xacro:if value="1.0"/>"#).contains("not a boolean"));
}

#[test]
fn element_attribute_and_comments() {
    assert_eq!(
        x(
            r#"<xacro:property name="t" value="link"/><xacro:element xacro:name="${t}" name="a"><xacro:attribute name="extra" value="${1+1}"/></xacro:element>"#
        ),
        r#"<link extra="2" name="a"/>"#
    );
    // comments directly before directives are dropped, others kept
    assert_eq!(
        x("<!-- kept -->\n<a/>\n<!-- dropped -->\n<xacro:property name=\"p\" value=\"1\"/>\n<b/>"),
        "<!-- kept -->\n<a/>\n<b/>"
    );
    assert_eq!(
        x("<!-- xacro:eval-comments --><!-- ${1+1} --><a/>"),
        "<!-- 2 -->\n<a/>"
    );
}

#[test]
fn namespaces_are_kept_except_xacro() {
    let out = run_with(
        r#"<gazebo xmlns:gz="http://gazebosim.org"><gz:plugin a="1"/></gazebo>"#,
        &XacroOptions::default(),
    )
    .unwrap();
    assert!(!out.contains("xmlns:xacro"), "{out}");
    assert!(
        out.contains(r#"<gazebo xmlns:gz="http://gazebosim.org">"#),
        "{out}"
    );
    assert!(out.contains(r#"<gz:plugin a="1"/>"#), "{out}");
    // an undeclared xacro prefix works as in Python xacro
    let out = expand_str(
        "<robot><xacro:property name=\"a\" value=\"1\"/><l n=\"${a}\"/></robot>",
        Path::new("r.xacro"),
        &XacroOptions::default(),
    )
    .unwrap();
    assert!(out.contains("<l n=\"1\"/>"), "{out}");
}

#[test]
fn environment_lookups_are_optional() {
    let hermetic = XacroOptions::default();
    assert_eq!(
        x_with(r#"<a v="$(optenv PATH fallback value)"/>"#, &hermetic),
        r#"<a v="fallback value"/>"#
    );
    assert!(
        run_with(r#"<a v="$(env PATH)"/>"#, &hermetic)
            .unwrap_err()
            .contains("environment variable 'PATH' is not set")
    );
    let env = XacroOptions {
        use_environment: true,
        ..Default::default()
    };
    let path = std::env::var("PATH").unwrap_or_default();
    assert_eq!(
        x_with(r#"<a v="$(env PATH)"/>"#, &env),
        format!(r#"<a v="{path}"/>"#)
    );
    assert!(
        run_with(r#"<a v="$(unknown x)"/>"#, &env)
            .unwrap_err()
            .contains("unknown substitution command 'unknown'")
    );
}

#[test]
fn includes_relative_find_and_namespaces() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path();
    std::fs::create_dir_all(root.join("pkg/urdf/inc")).unwrap();
    std::fs::create_dir_all(root.join("pkg/config")).unwrap();
    std::fs::write(
        root.join("pkg/urdf/inc/parts.xacro"),
        r#"<robot xmlns:xacro="http://ros.org/wiki/xacro"><xacro:property name="w" value="0.5"/>
<xacro:macro name="part" params="n"><link name="${n}" w="${w}"/></xacro:macro></robot>"#,
    )
    .unwrap();
    std::fs::write(
        root.join("pkg/config/c.yaml"),
        "sizes:\n  len: 2.5\n  angle: !degrees 90\n",
    )
    .unwrap();
    std::fs::write(
        root.join("pkg/urdf/top.urdf.xacro"),
        r#"<robot xmlns:xacro="http://ros.org/wiki/xacro" name="t">
  <xacro:include filename="inc/parts.xacro"/>
  <xacro:include filename="$(find pkg)/urdf/inc/parts.xacro" ns="p"/>
  <xacro:property name="cfg" value="${xacro.load_yaml('$(find pkg)/config/c.yaml')}"/>
  <xacro:part n="a"/>
  <xacro:p.part n="b"/>
  <x len="${cfg['sizes']['len']}" a="${cfg.sizes.angle}" nsw="${p.w}" rel="${load_yaml('../config/c.yaml').sizes.len}"/>
</robot>"#,
    )
    .unwrap();
    let opts = XacroOptions::default().package("pkg", root.join("pkg"));
    let out = expand_file(&root.join("pkg/urdf/top.urdf.xacro"), &opts).unwrap();
    assert!(out.contains(r#"<link name="a" w="0.5"/>"#), "{out}");
    assert!(out.contains(r#"<link name="b" w="0.5"/>"#), "{out}");
    assert!(
        out.contains(r#"<x a="1.5707963267948966" len="2.5" nsw="0.5" rel="2.5"/>"#),
        "{out}"
    );

    std::fs::write(root.join("pkg/urdf/bad.xacro"), "<robot xmlns:xacro=\"http://ros.org/wiki/xacro\">\n\n  <xacro:include filename=\"missing.xacro\"/>\n</robot>").unwrap();
    let e = expand_file(&root.join("pkg/urdf/bad.xacro"), &opts).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.starts_with("bad.xacro:3: cannot include 'missing.xacro'"),
        "{msg}"
    );
    assert_eq!(e.line(), Some(3));
    // optional includes may be missing
    std::fs::write(root.join("pkg/urdf/opt.xacro"), "<robot xmlns:xacro=\"http://ros.org/wiki/xacro\"><xacro:include filename=\"missing.xacro\" optional=\"true\"/><l/></robot>").unwrap();
    assert!(
        expand_file(&root.join("pkg/urdf/opt.xacro"), &opts)
            .unwrap()
            .contains("<l/>")
    );
    // a file including itself
    std::fs::write(root.join("pkg/urdf/self.xacro"), "<robot xmlns:xacro=\"http://ros.org/wiki/xacro\"><xacro:include filename=\"self.xacro\"/></robot>").unwrap();
    let e = expand_file(&root.join("pkg/urdf/self.xacro"), &opts)
        .unwrap_err()
        .to_string();
    assert!(e.contains("recursive include"), "{e}");
    // an XML error in an included file names that file
    std::fs::write(root.join("pkg/urdf/broken.xacro"), "<robot>\n<a>\n</robot>").unwrap();
    std::fs::write(root.join("pkg/urdf/inc_broken.xacro"), "<robot xmlns:xacro=\"http://ros.org/wiki/xacro\"><xacro:include filename=\"broken.xacro\"/></robot>").unwrap();
    let e = expand_file(&root.join("pkg/urdf/inc_broken.xacro"), &opts)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("broken.xacro:3: XML parse error"), "{e}");
}
