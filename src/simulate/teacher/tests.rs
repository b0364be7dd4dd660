use super::*;

#[test]
fn populations_out_of_range_are_refused_with_the_field() {
    let refused = |edit: fn(&mut Population), says: &str| {
        let mut p = Population::default();
        edit(&mut p);
        let e = p.validate().expect_err(says);
        assert_eq!(format!("`{}`", e.field), says, "{e}");
        assert!(e.to_string().starts_with(says), "{e} should name {says:?}");
    };
    refused(
        |p| {
            p.w_s = Range {
                min: -1e308,
                max: 1e308,
            }
        },
        "`w_s`",
    );
    refused(|p| p.b.max = f64::MAX, "`b`");
    refused(
        |p| p.demonstrator.gain = Range { min: 2.0, max: 1.0 },
        "`demonstrator.gain`",
    );
    refused(|p| p.demonstrator.lesson = 5.0, "`demonstrator.lesson`");
    refused(|p| p.demonstrator.noise.min = -1.0, "`demonstrator.noise`");
    refused(|p| p.resolution = 1e300, "`resolution`");
    assert!(Population::default().validate().is_ok());
}
