use super::*;

fn split(input: &[u8]) -> Vec<(usize, Result<String, ChunkError>)> {
    Datasets::new(input)
        .map(|c| c.unwrap())
        .map(|c| (c.line, c.text))
        .collect()
}

#[test]
fn json_lines_are_one_dataset_per_line_and_blank_lines_are_skipped() {
    let got = split(b"{\"a\": 1}\n\n{\"b\": [2]}\n");
    assert_eq!(
        got,
        [(1, Ok("{\"a\": 1}".into())), (3, Ok("{\"b\": [2]}".into()))]
    );
}

#[test]
fn pretty_printed_objects_span_their_lines_and_may_follow_each_other() {
    let input = b"{\n  \"a\": {\n    \"x\": \"}\"\n  }\n}\n{\n  \"b\": 2\n}\n{\"c\": 3}\n";
    let got = split(input);
    assert_eq!(got.len(), 3, "{got:?}");
    assert_eq!(got[0].0, 1);
    assert!(got[0].1.as_ref().unwrap().ends_with("}\n}"));
    assert_eq!(got[1], (6, Ok("{\n  \"b\": 2\n}".into())));
    assert_eq!(got[2], (9, Ok("{\"c\": 3}".into())));
}

#[test]
fn a_broken_line_does_not_swallow_the_next_dataset() {
    let got = split(b"{\"a\": [1,\n{\"b\": 2}\n");
    assert_eq!(
        got,
        [(1, Ok("{\"a\": [1,".into())), (2, Ok("{\"b\": 2}".into()))]
    );
}

#[test]
fn a_line_that_is_not_utf8_is_its_own_error_and_the_rest_go_on() {
    let got = split(b"{\"a\": \"\xff\"}\n{\"b\": 2}\n");
    assert_eq!(got.len(), 2);
    assert_eq!(got[0].0, 1);
    // `{"a": "` is seven bytes: the eighth is the first that is not UTF-8.
    assert_eq!(got[0].1, Err(ChunkError::NotUtf8(8)));
    assert_eq!(got[1], (2, Ok("{\"b\": 2}".into())));
}

#[test]
fn a_byte_order_mark_is_dropped() {
    assert_eq!(
        split(b"\xEF\xBB\xBF{\"a\": 1}\n"),
        [(1, Ok("{\"a\": 1}".into()))]
    );
}

#[test]
fn a_dataset_over_the_limit_is_refused_and_skipped() {
    let mut input = b"{\"a\": \"".to_vec();
    input.extend(std::iter::repeat_n(b'x', MAX_DATASET_BYTES + 10));
    input.extend(b"\"}\n{\"b\": 2}\n");
    let got = split(&input);
    assert_eq!(got.len(), 2);
    assert_eq!(got[0].1, Err(ChunkError::TooLong));
    assert_eq!(got[1], (2, Ok("{\"b\": 2}".into())));
}

#[test]
fn a_line_that_never_ends_stops_the_input_with_an_error() {
    let mut input = b"{\"a\": \"".to_vec();
    input.extend(std::iter::repeat_n(b'x', 2 * MAX_DATASET_BYTES + 10));
    input.extend(b"\"}\n{\"b\": 2}\n");
    let mut datasets = Datasets::new(&input[..]);
    let first = datasets.next().unwrap().unwrap();
    assert_eq!(first.text, Err(ChunkError::TooLong));
    let stop = datasets.next().unwrap().unwrap_err().to_string();
    assert!(
        stop.contains("line 1 runs on") && stop.contains("nothing after it"),
        "{stop}"
    );
    assert!(datasets.next().is_none(), "nothing after it is read");
}
