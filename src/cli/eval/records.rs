//! The CSV dialect of `dtcheck eval --input`, read strictly and one record
//! per line, so that a bad line can never take others with it.
//!
//! - Each line is one record (LF or CRLF line ends). Empty lines are no
//!   records and are passed over; a byte-order mark before the header is
//!   dropped.
//! - Fields are separated by commas. A field may be quoted (`"a, b"`), with
//!   spaces or tabs around the quotes, and `""` inside stands for one
//!   quote. A quoted field cannot span lines: a quote not closed on its
//!   line is an error, and the next line is read as the next record (RFC
//!   4180 allows line breaks in quoted fields, but then one stray quote
//!   silently swallows every following row).
//! - A quote anywhere else (`"ab"c`, `ab"c`), a line that is not UTF-8, a
//!   line of only spaces or tabs, a record with more or fewer fields than
//!   the header, and a line longer than [`MAX_LINE_BYTES`] are errors at
//!   their line and column.
//!
//! Thus the data records are exactly the non-empty lines after the header,
//! which is how a person counts the rows of the file.

use csv::StringRecord;
use std::io::{self, BufRead, BufReader, Read};

/// The longest line read; longer ones are bad rows (and memory stays
/// bounded whatever the input).
pub(super) const MAX_LINE_BYTES: usize = 1 << 20;

/// A line that is not a well-formed record.
#[derive(Debug, PartialEq, Eq)]
pub(super) struct Malformed {
    /// The line, from 1.
    pub(super) line: u64,
    /// The column, in characters from 1.
    pub(super) column: u64,
    /// What is wrong and how to fix it.
    pub(super) message: String,
}

/// What [`Records::next`] found.
#[derive(Debug, PartialEq, Eq)]
pub(super) enum Next {
    /// A record, now in the caller's `StringRecord`, from this line.
    Record { line: u64 },
    /// A line that is not a well-formed record.
    Malformed(Malformed),
    /// The end of the input.
    End,
}

/// Why reading stopped.
#[derive(Debug)]
pub(super) enum Failure {
    /// Reading the input failed.
    Read(io::Error),
    /// The `before_wait` callback failed.
    BeforeWait(io::Error),
}

/// The records of a CSV input, one line at a time.
pub(super) struct Records<R> {
    reader: BufReader<R>,
    line: Vec<u8>,
    line_number: u64,
    bytes_read: u64,
    /// The number of header fields, once the header is read.
    fields: Option<usize>,
    quoted: String,
}

impl<R: Read> Records<R> {
    pub(super) fn new(input: R) -> Records<R> {
        Records {
            reader: BufReader::with_capacity(1 << 16, input),
            line: Vec::new(),
            line_number: 0,
            bytes_read: 0,
            fields: None,
            quoted: String::new(),
        }
    }

    /// How much of the input has been read, in bytes.
    pub(super) fn bytes_read(&self) -> u64 {
        self.bytes_read
    }

    /// Reads the next record into `record`: the header first, then the
    /// data records, each of which must have as many fields as the header.
    /// `before_wait` is called whenever the next read may have to wait for
    /// the input (its buffer is empty), which is the moment to flush what
    /// was written so far, so that output streams as input arrives.
    pub(super) fn next(
        &mut self,
        record: &mut StringRecord,
        before_wait: &mut dyn FnMut() -> io::Result<()>,
    ) -> Result<Next, Failure> {
        loop {
            let Some(too_long) = self.read_line(before_wait)? else {
                return Ok(Next::End);
            };
            if self.line_number == 1 && self.line.starts_with("\u{feff}".as_bytes()) {
                self.line.drain(..3);
            }
            if self.line.is_empty() && !too_long {
                continue;
            }
            return match parse_line(
                &self.line,
                self.line_number,
                too_long,
                self.fields,
                record,
                &mut self.quoted,
            ) {
                Ok(()) => {
                    self.fields.get_or_insert(record.len());
                    Ok(Next::Record {
                        line: self.line_number,
                    })
                }
                Err(bad) => Ok(Next::Malformed(bad)),
            };
        }
    }

    /// What is left once the header has been read: the bytes read ahead
    /// (to be read before the rest), the input, the number of the last
    /// line read, and the bytes read so far.
    pub(super) fn into_rest(self) -> (Vec<u8>, R, u64, u64) {
        let ahead = self.reader.buffer().to_vec();
        let bytes_read = self.bytes_read;
        (
            ahead,
            self.reader.into_inner(),
            self.line_number,
            bytes_read,
        )
    }

    /// Reads the next line into `self.line`, without its line end. `None`
    /// at the end of the input; `Some(true)` if the line was too long (and
    /// only its beginning is kept).
    fn read_line(
        &mut self,
        before_wait: &mut dyn FnMut() -> io::Result<()>,
    ) -> Result<Option<bool>, Failure> {
        self.line.clear();
        let mut too_long = false;
        let mut read_any = false;
        loop {
            if self.reader.buffer().is_empty() {
                before_wait().map_err(Failure::BeforeWait)?;
            }
            let available = match self.reader.fill_buf() {
                Ok(available) => available,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(Failure::Read(e)),
            };
            if available.is_empty() {
                break;
            }
            read_any = true;
            let (chunk, used, ended) = match available.iter().position(|&b| b == b'\n') {
                Some(end) => (&available[..end], end + 1, true),
                None => (available, available.len(), false),
            };
            if self.line.len() + chunk.len() <= MAX_LINE_BYTES {
                self.line.extend_from_slice(chunk);
            } else {
                too_long = true;
            }
            self.reader.consume(used);
            self.bytes_read += used as u64;
            if ended {
                break;
            }
        }
        if !read_any {
            return Ok(None);
        }
        self.line_number += 1;
        if self.line.last() == Some(&b'\r') {
            self.line.pop();
        }
        Ok(Some(too_long))
    }
}

/// One line (without its line end, not empty unless `too_long`) as a
/// record with `expected` fields (the header's count; `None` for the
/// header itself), or why it is not one. A line that `too_long` was cut.
pub(super) fn parse_line(
    line: &[u8],
    line_number: u64,
    too_long: bool,
    expected: Option<usize>,
    record: &mut StringRecord,
    quoted: &mut String,
) -> Result<(), Malformed> {
    let malformed = |column: u64, message: String| {
        Err(Malformed {
            line: line_number,
            column,
            message,
        })
    };
    if too_long {
        return malformed(
            1,
            format!("the line is longer than {} MiB", MAX_LINE_BYTES >> 20),
        );
    }
    let text = match std::str::from_utf8(line) {
        Ok(text) => text,
        Err(e) => {
            let good = &line[..e.valid_up_to()];
            let column = characters(std::str::from_utf8(good).unwrap_or("")) + 1;
            let byte = line[e.valid_up_to()];
            return malformed(
                column,
                format!("the row is not valid UTF-8 (byte 0x{byte:02X}); save the file as UTF-8"),
            );
        }
    };
    if text.bytes().all(|b| b == b' ' || b == b'\t') {
        return malformed(
            1,
            "the row is blank (only spaces or tabs); delete the line".to_string(),
        );
    }
    split(text, expected, record, quoted)
        .or_else(|(at, message)| malformed(characters(&text[..at]) + 1, message))
}

fn characters(text: &str) -> u64 {
    text.chars().count() as u64
}

fn is_space(b: u8) -> bool {
    b == b' ' || b == b'\t'
}

/// Splits one line into `record`; on error, the byte offset in `line` of
/// the fault and what is wrong. `expected` is the header's field count.
fn split(
    line: &str,
    expected: Option<usize>,
    record: &mut StringRecord,
    quoted: &mut String,
) -> Result<(), (usize, String)> {
    record.clear();
    let bytes = line.as_bytes();
    let mut start = 0;
    loop {
        if expected == Some(record.len()) {
            return Err((
                start,
                format!(
                    "the row has more fields than the header's {} (quote a field that holds \
                     a comma)",
                    record.len()
                ),
            ));
        }
        let open = start + bytes[start..].iter().take_while(|&&b| is_space(b)).count();
        if bytes.get(open) == Some(&b'"') {
            quoted.clear();
            let mut from = open + 1;
            let close = loop {
                let Some(offset) = bytes[from..].iter().position(|&b| b == b'"') else {
                    return Err((
                        open,
                        "the quote that opens this field is not closed on this line; close \
                         it (a field cannot span lines)"
                            .to_string(),
                    ));
                };
                let quote = from + offset;
                quoted.push_str(&line[from..quote]);
                if bytes.get(quote + 1) == Some(&b'"') {
                    quoted.push('"');
                    from = quote + 2;
                } else {
                    break quote;
                }
            };
            let after = close
                + 1
                + bytes[close + 1..]
                    .iter()
                    .take_while(|&&b| is_space(b))
                    .count();
            record.push_field(quoted);
            match bytes.get(after) {
                None => break,
                Some(b',') => start = after + 1,
                Some(_) => {
                    return Err((
                        after,
                        "text after the closing quote of a field; quote the whole field and \
                         write each quote inside it as \"\""
                            .to_string(),
                    ))
                }
            }
        } else {
            let end = bytes[start..]
                .iter()
                .position(|&b| b == b',')
                .map_or(bytes.len(), |offset| start + offset);
            if let Some(offset) = bytes[start..end].iter().position(|&b| b == b'"') {
                return Err((
                    start + offset,
                    "a quote inside an unquoted field; quote the whole field and write each \
                     quote inside it as \"\""
                        .to_string(),
                ));
            }
            record.push_field(&line[start..end]);
            if end == bytes.len() {
                break;
            }
            start = end + 1;
        }
    }
    match expected {
        Some(expected) if record.len() < expected => Err((
            bytes.len(),
            format!(
                "the row has {} field{}, the header has {expected}",
                record.len(),
                if record.len() == 1 { "" } else { "s" }
            ),
        )),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_all(input: &[u8]) -> Vec<Result<Vec<String>, (u64, u64)>> {
        let mut records = Records::new(input);
        let mut record = StringRecord::new();
        let mut out = Vec::new();
        loop {
            match records.next(&mut record, &mut || Ok(())).unwrap() {
                Next::End => return out,
                Next::Record { .. } => out.push(Ok(record.iter().map(String::from).collect())),
                Next::Malformed(m) => out.push(Err((m.line, m.column))),
            }
        }
    }

    #[test]
    fn quoted_fields_lose_their_quotes_and_keep_doubled_ones() {
        let rows = read_all(b"a,b\n\"x, y\",\"say \"\"hi\"\"\"\n  \"p\"  ,q\n");
        assert_eq!(
            rows[1],
            Ok(vec!["x, y".to_string(), "say \"hi\"".to_string()])
        );
        assert_eq!(rows[2], Ok(vec!["p".to_string(), "q".to_string()]));
    }

    #[test]
    fn every_bad_line_is_one_bad_record_and_the_next_line_is_read_afresh() {
        let rows = read_all(b"a,b\n\"open,1\n2,3\nx\"y,1\n\"a\"b,1\n4,5,6\n7\n\n8,9");
        assert_eq!(
            rows[1..],
            [
                Err((2, 1)),
                Ok(vec!["2".to_string(), "3".to_string()]),
                Err((4, 2)),
                Err((5, 4)),
                Err((6, 5)),
                Err((7, 2)),
                Ok(vec!["8".to_string(), "9".to_string()]),
            ]
        );
    }

    #[test]
    fn an_overlong_line_is_one_bad_record() {
        let mut input = b"a,b\n".to_vec();
        input.extend(std::iter::repeat_n(b'x', MAX_LINE_BYTES + 10));
        input.extend(b"\n1,2\n");
        let rows = read_all(&input);
        assert_eq!(rows[1], Err((2, 1)));
        assert_eq!(rows[2], Ok(vec!["1".to_string(), "2".to_string()]));
    }
}
