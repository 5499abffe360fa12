//! The batch mode for the note's (1.9) in `f64`, `f64-naive` and
//! `correct`, as a pipeline over blocks of lines: a reader thread cuts the
//! input into blocks of whole lines, two evaluator threads evaluate blocks
//! ([`super::block`]), and this thread writes them in input order.
//!
//! Everything a person sees is as in the row-by-row path of `batch`: the
//! same output bytes, the same errors at the same rows and lines, the
//! same messages with `--skip-invalid`, in row order. A streamed output
//! (stdout, a FIFO) is flushed whenever the writer would wait for the
//! next block, and a block is cut as soon as the input pauses, so rows
//! still appear as their lines arrive. A first bad row stops the run at
//! once (the threads are left to end with the process).

use super::batch::{read_header, NoteRows};
use super::block::{BlockEvaluator, Evaluated, Problem};
use super::inputs::Setting;
use super::records::{Records, MAX_LINE_BYTES};
use crate::cli::output::{Output, Plan};
use crate::cli::{progress, say, CliError};
use dtcheck::timestep::Arithmetic;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{self, BufWriter, Read, Write};
use std::path::Path;
use std::sync::mpsc::{sync_channel, Receiver, SyncSender, TryRecvError};
use std::sync::{Arc, Mutex};

/// Bytes per block: some ten thousand rows of a typical sweep.
const BLOCK_BYTES: usize = 1 << 20;
/// Bytes asked of the input per read.
const READ_BYTES: usize = 1 << 18;
/// Evaluator threads (the machine this is tuned for has two cores; the
/// reader and the writer do little).
const EVALUATORS: usize = 2;

/// A block of whole lines from the reader.
struct Block {
    bytes: Vec<u8>,
    first_line: u64,
    /// The input's bytes read up to the end of this block.
    read_to: u64,
}

type Seq = u64;

/// Runs the batch of `input` with the fast path; as `batch::run_batch`.
pub(super) fn run(
    input: &Path,
    output: Option<&Path>,
    arith: Arithmetic,
    settings: &[Setting],
    skip_invalid: bool,
) -> Result<(), CliError> {
    let input_name = input.display().to_string();
    let read_error = |source| CliError::Io {
        action: "read",
        path: input.to_path_buf(),
        source,
    };
    let file = File::open(input).map_err(read_error)?;
    let input_meta = file.metadata().map_err(read_error)?;
    let plan = Plan::new(output, &[(input, &input_meta)])?;
    let mut records = Records::new(file);
    let output_column = "dt".to_string();
    let (mut headers, sources) = read_header(
        &mut records,
        input,
        &NoteRows::note_wanted(),
        settings,
        std::slice::from_ref(&output_column),
    )?;
    let fields = headers.len();

    let output = plan.open()?;
    let output_name = output.name().to_path_buf();
    let streamed = output.is_streamed();
    let write_error = |source| CliError::Io {
        action: "write",
        path: output_name.clone(),
        source,
    };
    let mut out = BufWriter::with_capacity(BLOCK_BYTES, output);
    let mut header_line = csv::WriterBuilder::new().from_writer(Vec::new());
    headers.push_field(&output_column);
    let _ = header_line.write_record(&headers);
    let header_bytes = header_line
        .into_inner()
        .map_err(|e| write_error(e.into_error()))?;
    out.write_all(&header_bytes).map_err(write_error)?;

    let (ahead, file, last_line, bytes_read) = records.into_rest();
    let (block_tx, block_rx) = sync_channel::<(Seq, io::Result<Block>)>(EVALUATORS);
    let (done_tx, done_rx) = sync_channel::<(Seq, io::Result<(Evaluated, u64)>)>(2 * EVALUATORS);
    std::thread::spawn(move || read_blocks(ahead, file, last_line + 1, bytes_read, block_tx));
    let block_rx = Arc::new(Mutex::new(block_rx));
    for _ in 0..EVALUATORS {
        let block_rx = Arc::clone(&block_rx);
        let done_tx = done_tx.clone();
        let mut evaluator = BlockEvaluator::new(arith, fields, &sources);
        std::thread::spawn(move || evaluate_blocks(&mut evaluator, &block_rx, &done_tx));
    }
    drop(done_tx);

    let bar = progress(input_meta.len(), "evaluating");
    let mut pending: BTreeMap<Seq, io::Result<(Evaluated, u64)>> = BTreeMap::new();
    let mut next: Seq = 0;
    let mut rows: u64 = 0;
    let mut skipped: u64 = 0;
    loop {
        let Some(result) = pending.remove(&next) else {
            let received = match done_rx.try_recv() {
                Ok(received) => Some(received),
                Err(TryRecvError::Empty) => {
                    // The next block is not ready: show what is written.
                    if streamed {
                        out.flush().map_err(write_error)?;
                    }
                    done_rx.recv().ok()
                }
                Err(TryRecvError::Disconnected) => None,
            };
            match received {
                Some((seq, result)) => {
                    pending.insert(seq, result);
                    continue;
                }
                None => break,
            }
        };
        next += 1;
        let (evaluated, read_to) = result.map_err(|source| {
            bar.finish_and_clear();
            read_error(source)
        })?;
        let mut written = 0;
        for issue in &evaluated.issues {
            out.write_all(&evaluated.out[written..issue.at])
                .map_err(write_error)?;
            written = issue.at;
            if let Err(stop) =
                skip_or_stop(&issue.problem, rows + issue.row, &input_name, skip_invalid)
            {
                bar.finish_and_clear();
                return Err(stop);
            }
            skipped += 1;
        }
        out.write_all(&evaluated.out[written..])
            .map_err(write_error)?;
        rows += evaluated.rows;
        bar.set_position(read_to);
    }
    bar.finish_and_clear();
    if !pending.is_empty() {
        return Err(write_error(io::Error::other(
            "an evaluator thread stopped before the input was read",
        )));
    }
    let output: Output = out.into_inner().map_err(|e| write_error(e.into_error()))?;
    output.finish()?;
    if skipped > 0 {
        return Err(CliError::RowsSkipped { skipped, rows });
    }
    Ok(())
}

/// Lists a bad row on stderr when `skip_invalid`, or the error that stops
/// the run.
fn skip_or_stop(
    problem: &Problem,
    row: u64,
    input_name: &str,
    skip_invalid: bool,
) -> Result<(), CliError> {
    match problem {
        Problem::Malformed(bad) if !skip_invalid => Err(CliError::Located {
            location: format!("{input_name}:{}:{}", bad.line, bad.column),
            message: bad.message.clone(),
            hint: None,
        }),
        Problem::Bad {
            line,
            column,
            message,
        } if !skip_invalid => Err(CliError::BadRow {
            path: input_name.to_string(),
            row,
            line: *line,
            column: column.clone(),
            message: message.clone(),
        }),
        Problem::Malformed(bad) => {
            say!(
                "skipped row {row} (line {}, column {}): {}",
                bad.line,
                bad.column,
                bad.message
            );
            Ok(())
        }
        Problem::Bad {
            line,
            column,
            message,
        } => {
            say!("skipped row {row} (line {line}), column `{column}`: {message}");
            Ok(())
        }
    }
}

/// The evaluator threads' loop: take the next block, evaluate it, hand it
/// to the writer; until the reader is done or the writer has stopped.
fn evaluate_blocks(
    evaluator: &mut BlockEvaluator,
    blocks: &Mutex<Receiver<(Seq, io::Result<Block>)>>,
    done: &SyncSender<(Seq, io::Result<(Evaluated, u64)>)>,
) {
    loop {
        let received = match blocks.lock() {
            Ok(rx) => rx.recv(),
            Err(_) => return,
        };
        let Ok((seq, block)) = received else {
            return;
        };
        let result = block.map(|b| (evaluator.evaluate(&b.bytes, b.first_line), b.read_to));
        if done.send((seq, result)).is_err() {
            return;
        }
    }
}

/// The reader thread: cuts `ahead` and then the rest of `input` into
/// blocks of whole lines, numbered from `first_line`. A block is sent
/// when it reaches [`BLOCK_BYTES`] or when a read comes back short (the
/// input pauses, as a pipe does), so that rows stream. A line longer than
/// [`MAX_LINE_BYTES`] is cut to its first `MAX_LINE_BYTES + 1` bytes (the
/// evaluator reports it as too long), so memory stays bounded.
fn read_blocks(
    ahead: Vec<u8>,
    mut input: File,
    first_line: u64,
    mut bytes_read: u64,
    blocks: SyncSender<(Seq, io::Result<Block>)>,
) {
    bytes_read += ahead.len() as u64;
    let mut buf = ahead;
    let mut next_line = first_line;
    let mut seq: Seq = 0;
    // Within an overlong line: drop bytes up to its line end.
    let mut cutting = false;
    // Whether the input may have paused: the last read came back short
    // (and, at the start, the header's read may have brought whole rows).
    let mut paused = true;
    loop {
        let complete = memchr::memrchr(b'\n', &buf).map_or(0, |i| i + 1);
        if complete > 0 && (complete >= BLOCK_BYTES || paused) {
            let rest = buf.split_off(complete);
            let block = std::mem::replace(&mut buf, rest);
            if !send(&blocks, &mut seq, block, bytes_read, &mut next_line) {
                return;
            }
        }
        let start = buf.len();
        buf.resize(start + READ_BYTES, 0);
        let n = match input.read(&mut buf[start..]) {
            Ok(n) => n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {
                buf.truncate(start);
                continue;
            }
            Err(e) => {
                let _ = blocks.send((seq, Err(e)));
                return;
            }
        };
        buf.truncate(start + n);
        bytes_read += n as u64;
        paused = n < READ_BYTES;
        if n == 0 {
            if !buf.is_empty() {
                let bytes = std::mem::take(&mut buf);
                send(&blocks, &mut seq, bytes, bytes_read, &mut next_line);
            }
            return;
        }
        if cutting {
            match memchr::memchr(b'\n', &buf[start..]) {
                None => {
                    buf.truncate(start);
                    continue;
                }
                Some(i) => {
                    buf.drain(start..start + i);
                    cutting = false;
                }
            }
        }
        let complete = memchr::memrchr(b'\n', &buf).map_or(0, |i| i + 1);
        if buf.len() - complete > MAX_LINE_BYTES + 1 {
            buf.truncate(complete + MAX_LINE_BYTES + 1);
            cutting = true;
        }
    }
}

/// Sends one block, numbered `seq` (then counted on), whose first line is
/// `next_line` (then moved past its lines); false once nobody listens.
fn send(
    blocks: &SyncSender<(Seq, io::Result<Block>)>,
    seq: &mut Seq,
    bytes: Vec<u8>,
    read_to: u64,
    next_line: &mut u64,
) -> bool {
    let first_line = *next_line;
    *next_line += memchr::memchr_iter(b'\n', &bytes).count() as u64;
    let block = Block {
        bytes,
        first_line,
        read_to,
    };
    let sent = blocks.send((*seq, Ok(block))).is_ok();
    *seq += 1;
    sent
}
