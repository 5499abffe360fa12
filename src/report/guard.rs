//! Rendering a template with bounded time, output and memory.
//!
//! A report template is a program: tera has loops, and `range` yields up to
//! 100000 numbers, so two nested loops over it write 10¹⁰ pieces of text
//! (the page grows at tens of MB/s and never ends). tera offers no hook to
//! count instructions, so the bounds are enforced around it, in two layers:
//!
//! 1. Before rendering, [`screen`] reads the template's tags and allows
//!    only those whose effect ends with the loop iteration that runs them:
//!    `if`/`elif`/`else`, `for`, `set NAME = …`, `break`, `continue` and
//!    `raw`. Refused are the tags that make a value outlive an iteration or
//!    collect output out of sight of the writer: `set_global`, capturing
//!    `set` blocks, `filter` sections, components, blocks, `include` and
//!    `extends` (a report template is one file, so the last three have
//!    nothing to refer to anyway). What one iteration does is bounded by
//!    tera's own limits on an expression; what the loops add up to goes to
//!    the writer.
//! 2. [`render`] runs tera on a thread of its own and writes into a writer
//!    that refuses to grow beyond [`Limits::output`]; autoescaped values go
//!    through an escape function that checks the same cancellation flag.
//!    The caller waits in short slices and gives up when the render takes
//!    longer than [`Limits::time`] or (on Linux, where the process's
//!    resident memory can be read from `/proc/self/status`, the one thing
//!    this module reads) when the process has grown by more than
//!    [`Limits::memory`]. Giving up raises the flag, so the render stops at
//!    its next write; a render that never writes again runs on in the
//!    background until the process ends, which for the command line is
//!    right after the error is printed.
//!
//! Every refusal is a [`RenderError`] naming the template, which the
//! command line reports as bad input.

use super::RenderError;
use std::cell::RefCell;
use std::io::{self, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::{Duration, Instant};

/// What a render may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Largest page, in bytes.
    pub output: usize,
    /// Longest wall-clock time.
    pub time: Duration,
    /// Largest growth of the process's resident memory while rendering, in
    /// bytes (checked where the operating system tells it).
    pub memory: u64,
}

impl Default for Limits {
    /// 128 MiB of page, 20 s, 512 MiB of memory: a hundred times what the
    /// built-in template needs for the note with 100000 mutants.
    fn default() -> Self {
        Limits {
            output: 128 << 20,
            time: Duration::from_secs(20),
            memory: 512 << 20,
        }
    }
}

/// The tags a report template may use (the first word inside `{% … %}`).
const ALLOWED_TAGS: [&str; 11] = [
    "if", "elif", "else", "endif", "for", "endfor", "set", "break", "continue", "raw", "endraw",
];

/// Refuse a template that uses a tag outside `ALLOWED_TAGS`, or `set`
/// in its capturing form (`{% set x %}…{% endset %}`), at the line where it
/// is written.
pub fn screen(name: &str, source: &str) -> Result<(), RenderError> {
    let mut rest = source;
    let mut offset = 0;
    let mut in_raw = false;
    while let Some(open) = rest.find("{%") {
        let start = offset + open;
        let body_start = open + 2;
        let Some(close) = rest[body_start..].find("%}") else {
            // An unclosed tag is tera's to report, with its own message.
            return Ok(());
        };
        let body = rest[body_start..body_start + close]
            .trim_start_matches('-')
            .trim_end_matches('-')
            .trim();
        let word: String = body
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        let line = source[..start].matches('\n').count() + 1;
        let refuse = |what: String| {
            Err(RenderError::Refused {
                template: name.to_string(),
                line,
                message: what,
            })
        };
        if in_raw {
            in_raw = word != "endraw";
        } else if word == "raw" {
            in_raw = true;
        } else if !ALLOWED_TAGS.contains(&word.as_str()) {
            return refuse(format!(
                "the tag `{{% {word} %}}` is not allowed in a report template (allowed: if, \
                 elif, else, for, set NAME = …, break, continue, raw), so that rendering stays \
                 bounded"
            ));
        } else if word == "set" && !is_assignment(&body[3..]) {
            return refuse(
                "a capturing `{% set NAME %}…{% endset %}` block is not allowed in a report \
                 template; assign a value with `{% set NAME = … %}`"
                    .to_string(),
            );
        }
        let consumed = body_start + close + 2;
        offset += consumed;
        rest = &rest[consumed..];
    }
    Ok(())
}

/// Whether the rest of a `set` tag is `NAME = …`.
fn is_assignment(rest: &str) -> bool {
    let rest = rest.trim_start();
    let name_len = rest
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .map(char::len_utf8)
        .sum::<usize>();
    name_len > 0 && rest[name_len..].trim_start().starts_with('=')
}

thread_local! {
    /// The cancellation flag of the render running on this thread, for the
    /// escape function (a plain `fn`, so it cannot capture it).
    static CANCELLED: RefCell<Option<Arc<AtomicBool>>> = const { RefCell::new(None) };
}

/// A writer into memory that refuses to pass `cap` bytes or to go on once
/// the render is cancelled.
struct CappedWriter {
    buffer: Vec<u8>,
    cap: usize,
    cancelled: Arc<AtomicBool>,
    overflowed: bool,
}

impl Write for CappedWriter {
    fn write(&mut self, data: &[u8]) -> io::Result<usize> {
        if self.cancelled.load(Ordering::Relaxed) {
            return Err(io::Error::other("rendering cancelled"));
        }
        if self.buffer.len() + data.len() > self.cap {
            self.overflowed = true;
            return Err(io::Error::other("the page is too large"));
        }
        self.buffer.extend_from_slice(data);
        Ok(data.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// tera's HTML escaping, stopped once the render is cancelled (autoescaped
/// values are written through it, also where the writer does not see them).
fn escape_or_stop(text: &str, out: &mut dyn Write) -> io::Result<()> {
    let cancelled = CANCELLED.with(|c| {
        c.borrow()
            .as_ref()
            .is_some_and(|flag| flag.load(Ordering::Relaxed))
    });
    if cancelled {
        return Err(io::Error::other("rendering cancelled"));
    }
    tera::escape_html(text, out)
}

/// Render template `name` of `tera` with `context` within `limits`.
pub fn render(
    mut tera: tera::Tera,
    name: &str,
    context: tera::Context,
    limits: Limits,
) -> Result<String, RenderError> {
    tera.set_escape_fn(escape_or_stop);
    let cancelled = Arc::new(AtomicBool::new(false));
    let (send, receive) = mpsc::channel();
    let template = name.to_string();
    let flag = Arc::clone(&cancelled);
    let started = Instant::now();
    let memory_before = resident_bytes();
    let spawned = std::thread::Builder::new()
        .name("render".into())
        .spawn(move || {
            CANCELLED.with(|c| *c.borrow_mut() = Some(Arc::clone(&flag)));
            let mut out = CappedWriter {
                buffer: Vec::new(),
                cap: limits.output,
                cancelled: flag,
                overflowed: false,
            };
            let result = tera.render_to(&template, &context, &mut out);
            // The receiver is gone only when the caller gave up already.
            let _ = send.send((result, out));
        });
    if spawned.is_err() {
        return Err(RenderError::Template(
            "no thread could be started to render the report".into(),
        ));
    }
    let give_up = |error: RenderError| {
        cancelled.store(true, Ordering::Relaxed);
        Err(error)
    };
    loop {
        match receive.recv_timeout(Duration::from_millis(5)) {
            Ok((_, out)) if out.overflowed => {
                return Err(RenderError::Exhausted {
                    template: name.to_string(),
                    what: format!("the page grew beyond {} MiB", limits.output >> 20),
                })
            }
            Ok((Ok(()), out)) => {
                return String::from_utf8(out.buffer).map_err(|_| {
                    RenderError::Template("the rendered page is not UTF-8 text".into())
                })
            }
            Ok((Err(e), _)) => return Err(RenderError::Template(super::error_chain(&e))),
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(RenderError::Template(
                    "the renderer stopped without a result".into(),
                ))
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
        }
        if started.elapsed() > limits.time {
            return give_up(RenderError::Exhausted {
                template: name.to_string(),
                what: format!("rendering took longer than {} s", limits.time.as_secs()),
            });
        }
        if let (Some(before), Some(now)) = (memory_before, resident_bytes()) {
            if now.saturating_sub(before) > limits.memory {
                return give_up(RenderError::Exhausted {
                    template: name.to_string(),
                    what: format!("rendering needed more than {} MiB", limits.memory >> 20),
                });
            }
        }
    }
}

/// The process's resident memory in bytes, where the system says (Linux).
fn resident_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused_line(source: &str) -> Option<usize> {
        match screen("index.html", source) {
            Err(RenderError::Refused { line, .. }) => Some(line),
            _ => None,
        }
    }

    #[test]
    fn the_built_in_template_passes_the_screen() {
        assert!(screen("index.html", super::super::INDEX_TEMPLATE).is_ok());
    }

    #[test]
    fn tags_that_outlive_an_iteration_are_refused_at_their_line() {
        assert_eq!(
            refused_line("a\n{% for i in range(end=3) %}\n{% set_global x = x ~ x %}{% endfor %}"),
            Some(3)
        );
        assert_eq!(refused_line("{% set x %}big{% endset %}"), Some(1));
        assert_eq!(
            refused_line("{%- filter upper -%}x{% endfilter %}"),
            Some(1)
        );
        assert_eq!(refused_line("{% include \"other.html\" %}"), Some(1));
        assert_eq!(refused_line("{% set x = 1 %}{% set y=2 %}{{ x }}"), None);
        // Inside `raw`, tags are text.
        assert_eq!(
            refused_line("{% raw %}{% set_global x = 1 %}{% endraw %}"),
            None
        );
    }

    #[test]
    fn nested_loops_stop_at_the_output_cap() {
        let mut tera = tera::Tera::new();
        tera.add_raw_template(
            "index.html",
            "{% for i in range(end=100000) %}{% for j in range(end=100000) %}xxxxxxxx{% endfor %}{% endfor %}",
        )
        .expect("parses");
        let limits = Limits {
            output: 1 << 20,
            ..Limits::default()
        };
        let started = Instant::now();
        let result = render(tera, "index.html", tera::Context::new(), limits);
        assert!(
            matches!(&result, Err(RenderError::Exhausted { template, .. }) if template == "index.html"),
            "{result:?}"
        );
        assert!(started.elapsed() < Duration::from_secs(5));
    }

    #[test]
    fn a_render_that_writes_nothing_stops_at_the_time_limit() {
        let mut tera = tera::Tera::new();
        tera.add_raw_template(
            "index.html",
            // 2·10⁷ silent iterations: seconds of work, and it ends (the
            // thread left behind must not outlive the test by long).
            "{% for i in range(end=100000) %}{% for j in range(end=200) %}{% endfor %}{% endfor %}x",
        )
        .expect("parses");
        let limits = Limits {
            time: Duration::from_millis(50),
            ..Limits::default()
        };
        let result = render(tera, "index.html", tera::Context::new(), limits);
        assert!(
            matches!(&result, Err(RenderError::Exhausted { what, .. }) if what.contains("longer than")),
            "{result:?}"
        );
    }

    #[test]
    fn values_are_still_escaped() {
        let mut tera = tera::Tera::new();
        tera.add_raw_template("index.html", "<p>{{ x }}</p>")
            .expect("parses");
        let mut context = tera::Context::new();
        context.insert("x", "<b>&</b>");
        let page = render(tera, "index.html", context, Limits::default()).expect("renders");
        assert_eq!(page, "<p>&lt;b&gt;&amp;&lt;/b&gt;</p>");
    }
}
