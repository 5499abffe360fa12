//! A headless Chromium driven through the DevTools protocol over
//! `--remote-debugging-pipe`: commands are JSON messages written to the
//! browser's file descriptor 3, answers and events NUL-terminated JSON read
//! from its descriptor 4. No WebSocket, no port, no network.
//!
//! Only what the browser test needs: open a page in one tab, call methods
//! in that tab's session, wait for events, decode the base64 the browser
//! returns. Every wait is bounded; the browser is killed when dropped.

use serde_json::{json, Value};
use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::os::fd::{FromRawFd, RawFd};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

/// How long any one command or wait may take.
const PATIENCE: Duration = Duration::from_secs(60);

/// The browser binary: `$DTCHECK_CHROMIUM`, or `chromium` /
/// `chromium-browser` on the `PATH`.
pub fn find() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("DTCHECK_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser"] {
            let candidate = dir.join(name);
            if candidate.is_file() {
                return Some(candidate);
            }
        }
    }
    None
}

/// A running browser with one tab attached.
pub struct Browser {
    child: Child,
    commands: File,
    messages: Receiver<Value>,
    next_id: u64,
    session: String,
    /// Events that arrived while waiting for an answer.
    pending: Vec<Value>,
    _profile: tempfile::TempDir,
}

fn pipe() -> (RawFd, RawFd) {
    let mut fds = [0; 2];
    // SAFETY: `fds` has room for the two descriptors `pipe2` writes.
    let r = unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) };
    assert_eq!(r, 0, "pipe2: {}", std::io::Error::last_os_error());
    (fds[0], fds[1])
}

impl Browser {
    /// Starts `binary` headless with a new empty profile and opens a tab.
    pub fn launch(binary: &Path) -> Result<Browser, String> {
        let profile = tempfile::tempdir().map_err(|e| e.to_string())?;
        let (to_browser_read, to_browser_write) = pipe();
        let (from_browser_read, from_browser_write) = pipe();
        let mut command = Command::new(binary);
        command
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-quic",
                "--no-first-run",
                "--no-default-browser-check",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--disable-extensions",
                "--hide-scrollbars",
                "--remote-debugging-pipe",
            ])
            .arg(format!("--user-data-dir={}", profile.path().display()))
            .arg("about:blank")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        // SAFETY: between fork and exec only async-signal-safe calls are
        // made. The pipe ends are first copied above 10, so that neither
        // is overwritten when the other is put in place, then put at the
        // descriptors the browser expects (dup2 clears close-on-exec).
        unsafe {
            command.pre_exec(move || {
                let read = libc::fcntl(to_browser_read, libc::F_DUPFD, 10);
                let write = libc::fcntl(from_browser_write, libc::F_DUPFD, 10);
                if read < 0 || write < 0 || libc::dup2(read, 3) < 0 || libc::dup2(write, 4) < 0 {
                    return Err(std::io::Error::last_os_error());
                }
                libc::close(read);
                libc::close(write);
                Ok(())
            });
        }
        let spawned = command.spawn();
        // SAFETY: each descriptor is owned here and closed exactly once.
        unsafe {
            libc::close(to_browser_read);
            libc::close(from_browser_write);
        }
        let child = spawned.map_err(|e| format!("{}: {e}", binary.display()))?;
        // SAFETY: the descriptors are open and owned by nothing else.
        let commands = unsafe { File::from_raw_fd(to_browser_write) };
        let answers = unsafe { File::from_raw_fd(from_browser_read) };
        let (send, messages) = channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(answers);
            let mut buffer = Vec::new();
            loop {
                buffer.clear();
                match reader.read_until(0, &mut buffer) {
                    Ok(0) | Err(_) => break,
                    Ok(_) => {
                        if buffer.last() == Some(&0) {
                            buffer.pop();
                        }
                        if let Ok(v) = serde_json::from_slice::<Value>(&buffer) {
                            if send.send(v).is_err() {
                                break;
                            }
                        }
                    }
                }
            }
        });
        let mut browser = Browser {
            child,
            commands,
            messages,
            next_id: 0,
            session: String::new(),
            pending: Vec::new(),
            _profile: profile,
        };
        let target = browser.send(None, "Target.createTarget", json!({ "url": "about:blank" }))?;
        let target_id = target["targetId"]
            .as_str()
            .ok_or("no targetId")?
            .to_string();
        let attached = browser.send(
            None,
            "Target.attachToTarget",
            json!({ "targetId": target_id, "flatten": true }),
        )?;
        browser.session = attached["sessionId"]
            .as_str()
            .ok_or("no sessionId")?
            .to_string();
        browser.call("Page.enable", json!({}))?;
        browser.call("Runtime.enable", json!({}))?;
        Ok(browser)
    }

    fn send(
        &mut self,
        session: Option<&str>,
        method: &str,
        params: Value,
    ) -> Result<Value, String> {
        self.next_id += 1;
        let id = self.next_id;
        let mut message = json!({ "id": id, "method": method, "params": params });
        if let Some(s) = session {
            message["sessionId"] = json!(s);
        }
        let mut bytes = serde_json::to_vec(&message).map_err(|e| e.to_string())?;
        bytes.push(0);
        self.commands
            .write_all(&bytes)
            .map_err(|e| format!("{method}: the browser went away: {e}"))?;
        let deadline = Instant::now() + PATIENCE;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.messages.recv_timeout(left) {
                Ok(v) if v["id"].as_u64() == Some(id) => {
                    if let Some(e) = v.get("error") {
                        return Err(format!("{method}: {e}"));
                    }
                    return Ok(v["result"].clone());
                }
                Ok(v) => self.pending.push(v),
                Err(RecvTimeoutError::Timeout) => {
                    return Err(format!("{method}: no answer in {PATIENCE:?}"))
                }
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(format!("{method}: the browser closed"))
                }
            }
        }
    }

    /// Calls `method` in the tab.
    pub fn call(&mut self, method: &str, params: Value) -> Result<Value, String> {
        let session = self.session.clone();
        self.send(Some(&session), method, params)
    }

    /// Waits for the tab's event `method`, dropping the events before it.
    pub fn wait_for(&mut self, method: &str) -> Result<Value, String> {
        if let Some(i) = self.pending.iter().position(|v| v["method"] == method) {
            let v = self.pending.remove(i);
            self.pending.drain(..i);
            return Ok(v["params"].clone());
        }
        self.pending.clear();
        let deadline = Instant::now() + PATIENCE;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.messages.recv_timeout(left) {
                Ok(v) if v["method"] == method => return Ok(v["params"].clone()),
                Ok(_) => {}
                Err(_) => return Err(format!("no {method} in {PATIENCE:?}")),
            }
        }
    }

    /// Loads `url` and waits until the page and its fonts are ready.
    pub fn open(&mut self, url: &str) -> Result<(), String> {
        self.pending.clear();
        self.call("Page.navigate", json!({ "url": url }))?;
        self.wait_for("Page.loadEventFired")?;
        self.evaluate("document.fonts.ready.then(() => true)")?;
        Ok(())
    }

    /// Evaluates a JavaScript expression (awaiting a promise) and returns
    /// its value as JSON.
    pub fn evaluate(&mut self, expression: &str) -> Result<Value, String> {
        let r = self.call(
            "Runtime.evaluate",
            json!({ "expression": expression, "returnByValue": true, "awaitPromise": true }),
        )?;
        if let Some(e) = r.get("exceptionDetails") {
            return Err(format!("{expression}: {e}"));
        }
        Ok(r["result"]["value"].clone())
    }

    /// Sets the viewport: CSS width and height, and whether it is a phone.
    pub fn viewport(&mut self, width: u32, height: u32, mobile: bool) -> Result<(), String> {
        self.call(
            "Emulation.setDeviceMetricsOverride",
            json!({ "width": width, "height": height, "deviceScaleFactor": 1, "mobile": mobile }),
        )?;
        Ok(())
    }

    /// A PNG of the page region `(x, y, width, height)` in CSS pixels.
    pub fn screenshot(&mut self, clip: (f64, f64, f64, f64)) -> Result<Vec<u8>, String> {
        let (x, y, width, height) = clip;
        let r = self.call(
            "Page.captureScreenshot",
            json!({
                "format": "png",
                "captureBeyondViewport": true,
                "clip": { "x": x, "y": y, "width": width, "height": height, "scale": 1 }
            }),
        )?;
        base64(r["data"].as_str().ok_or("no screenshot data")?)
    }

    /// A PNG of what the viewport shows now.
    pub fn viewport_screenshot(&mut self) -> Result<Vec<u8>, String> {
        let r = self.call("Page.captureScreenshot", json!({ "format": "png" }))?;
        base64(r["data"].as_str().ok_or("no screenshot data")?)
    }

    /// The page printed to PDF on A4 with the page's own `@page` rules,
    /// bookmarks made from its headings.
    pub fn pdf(&mut self) -> Result<Vec<u8>, String> {
        let r = self.call(
            "Page.printToPDF",
            json!({
                "printBackground": true,
                "preferCSSPageSize": true,
                "paperWidth": 8.27,
                "paperHeight": 11.69,
                "generateDocumentOutline": true,
                "generateTaggedPDF": true
            }),
        )?;
        base64(r["data"].as_str().ok_or("no PDF data")?)
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Decodes standard base64.
pub fn base64(text: &str) -> Result<Vec<u8>, String> {
    let value = |c: u8| -> Result<u32, String> {
        Ok(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return Err(format!("not base64: {:?}", c as char)),
        } as u32)
    };
    let bytes: Vec<u8> = text.bytes().filter(|b| !b.is_ascii_whitespace()).collect();
    let mut out = Vec::with_capacity(bytes.len() / 4 * 3);
    for chunk in bytes.chunks(4) {
        let data: Vec<u8> = chunk.iter().copied().filter(|&b| b != b'=').collect();
        let mut n = 0u32;
        for (i, &b) in data.iter().enumerate() {
            n |= value(b)? << (18 - 6 * i);
        }
        let produced = data.len().saturating_sub(1);
        for i in 0..produced {
            out.push((n >> (16 - 8 * i)) as u8);
        }
    }
    Ok(out)
}
