//! Framing and parsing against the protocol as docs/uarm.md describes it.

use super::*;

#[test]
fn requests_are_framed_with_ids_that_wrap() {
    assert_eq!(frame(7, POSITION), "#7 P2220\n");
    assert_eq!(next_id(1), 2);
    assert_eq!(next_id(MAX_ID), 1);
}

#[test]
fn commands_are_short_plain_decimals() {
    let p = Point {
        x: 200.0,
        y: -0.004,
        z: 100.0,
    };
    assert_eq!(move_to(p, 200.0), "G0 X200.00 Y0.00 Z100.00 F200.00");
    let far = Point {
        x: -359.999,
        y: -359.999,
        z: -359.999,
    };
    assert!(move_to(far, 250.0).len() < MAX_LINE);
    assert_eq!(reachable(p, Firmware::V4), "M2222 X200.00 Y0.00 Z100.00 P0");
    assert_eq!(reachable(p, Firmware::V3), "M2222 X200.00 Y0.00 Z100.00 S0");
}

#[test]
fn replies_with_and_without_ids() {
    assert_eq!(
        parse_line("$12 ok X200.0000 Y0.0000 Z150.0000\r"),
        Line::Reply {
            id: Some(12),
            body: Body::Ok("X200.0000 Y0.0000 Z150.0000".into())
        }
    );
    assert_eq!(
        parse_line("$3 ok"),
        Line::Reply {
            id: Some(3),
            body: Body::Ok(String::new())
        }
    );
    assert_eq!(
        parse_line("ok V1"),
        Line::Reply {
            id: None,
            body: Body::Ok("V1".into())
        }
    );
    assert_eq!(
        parse_line("$5"),
        Line::Reply {
            id: Some(5),
            body: Body::Empty
        },
        "V4 parse error"
    );
}

#[test]
fn every_error_code_is_parsed_and_explained() {
    for code in 20..=27u8 {
        assert_eq!(
            parse_line(&format!("$9 E{code}")),
            Line::Reply {
                id: Some(9),
                body: Body::Error(ErrorCode(code))
            }
        );
        let meaning = ErrorCode(code).meaning();
        assert!(meaning.starts_with(&format!("E{code}")), "{meaning}");
    }
    assert!(ErrorCode(24).meaning().contains("power"));
    assert!(ErrorCode(27).meaning().contains("detached"));
    assert!(ErrorCode(22).meaning().contains("reach"));
    assert_eq!(parse_line("E23 buffer full"), Line::Refused(ErrorCode(23)));
    assert_eq!(parse_line("error: E23"), Line::Refused(ErrorCode(23)));
}

#[test]
fn reports_banner_and_chatter() {
    assert_eq!(parse_line("@1"), Line::Report(Report::Ready));
    assert_eq!(
        parse_line("@3 X200.00 Y1.00 Z150.00 R90.00"),
        Line::Report(Report::Position(Point {
            x: 200.0,
            y: 1.0,
            z: 150.0
        }))
    );
    assert_eq!(parse_line("@5 V0"), Line::Report(Report::Power(false)));
    assert_eq!(parse_line("@9 V0"), Line::Report(Report::Stopped));
    assert!(matches!(
        parse_line("@6 N0 V1"),
        Line::Report(Report::Limit(_))
    ));
    assert!(matches!(
        parse_line("device name : SwiftPro"),
        Line::Banner(_)
    ));
    assert!(matches!(parse_line("soft ver : V4.10.0"), Line::Banner(_)));
    assert!(matches!(parse_line("echo:Marlin 1.1"), Line::Banner(_)));
    assert!(matches!(parse_line("start"), Line::Banner(_)));
    assert!(matches!(parse_line("sscanf 1"), Line::Chatter(_)));
}

#[test]
fn malformed_lines_are_chatter_not_panics() {
    for junk in [
        "",
        "$",
        "$x ok",
        "$99999999 ok",
        "@",
        "@3 Xabc",
        "\u{1}\u{2}",
        "ok!",
        "E",
        "E2x y",
    ] {
        let _ = parse_line(junk);
    }
    assert!(matches!(parse_line("$x ok"), Line::Chatter(_)));
    assert!(matches!(
        parse_line("@3 Xabc"),
        Line::Report(Report::Other(_))
    ));
}

#[test]
fn payloads() {
    assert_eq!(parse_flag("V1"), Some(true));
    assert_eq!(parse_flag("V0"), Some(false));
    assert_eq!(parse_flag("V2"), None);
    assert_eq!(
        parse_xyz("X1.5 Y-2 Z3"),
        Some(Point {
            x: 1.5,
            y: -2.0,
            z: 3.0
        })
    );
    assert_eq!(parse_xyz("X1.5 Y-2"), None);
    assert_eq!(
        parse_version("V4.10.0"),
        Some(("V4.10.0".into(), Firmware::V4))
    );
    assert_eq!(
        parse_version("VV3.2.0"),
        Some(("V3.2.0".into(), Firmware::V3))
    );
    assert_eq!(parse_version("SwiftPro"), None);
}
