//! `auvpf serve-web`: serves the browser playground (`scripts/build-web.sh` builds it
//! into `web/dist`) over HTTP on the local machine. A small file server on the standard
//! library: GET and HEAD of the directory's files, `/` for `index.html`, the MIME types a
//! browser needs (`application/wasm` for the module), nothing outside the directory.

use crate::cli::ServeWebArgs;
use crate::report::Report;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Component, Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

/// The longest request head read, bytes.
const MAX_HEAD: u64 = 16 * 1024;
/// How long a connection may take to send its request.
const READ_TIMEOUT: Duration = Duration::from_secs(10);

pub fn serve_web(a: ServeWebArgs) -> Result<ExitCode, Report> {
    let root = a.dir.canonicalize().map_err(|e| {
        Report::input(format!(
            "--dir {}: {e}; build the page first with scripts/build-web.sh",
            a.dir.display()
        ))
    })?;
    if !root.join("index.html").is_file() {
        return Err(Report::input(format!(
            "--dir {}: no index.html there; build the page with scripts/build-web.sh",
            a.dir.display()
        )));
    }
    let listener = TcpListener::bind((a.bind.as_str(), a.port))
        .map_err(|e| Report::input(format!("--bind {} --port {}: {e}", a.bind, a.port)))?;
    let addr = listener
        .local_addr()
        .map_err(|e| Report::failed(format!("the listening address: {e}")))?;
    outln!(
        "serving {} at http://{addr}/ (Ctrl-C stops)",
        a.dir.display()
    );
    for stream in listener.incoming() {
        let Ok(stream) = stream else { continue };
        let root = root.clone();
        // One thread a connection: a slow client never holds up the page's other files.
        std::thread::spawn(move || {
            let _ = answer(stream, &root);
        });
    }
    Ok(ExitCode::SUCCESS)
}

/// Reads one request and answers it; the connection is closed afterwards.
fn answer(mut stream: TcpStream, root: &Path) -> std::io::Result<()> {
    stream.set_read_timeout(Some(READ_TIMEOUT))?;
    let mut head = BufReader::new((&stream).take(MAX_HEAD));
    let mut request_line = String::new();
    head.read_line(&mut request_line)?;
    // The rest of the head (headers) up to the blank line; the body, if any, is ignored.
    let mut line = String::new();
    while head.read_line(&mut line)? > 0 && !line.trim_end().is_empty() {
        line.clear();
    }
    let mut parts = request_line.split_whitespace();
    let (method, target) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
    if method != "GET" && method != "HEAD" {
        return respond(&mut stream, 405, "text/plain", b"only GET and HEAD\n", true);
    }
    let Some(file) = resolve(root, target) else {
        return respond(
            &mut stream,
            404,
            "text/plain",
            b"not found\n",
            method == "GET",
        );
    };
    match std::fs::read(&file) {
        Ok(body) => respond(&mut stream, 200, mime(&file), &body, method == "GET"),
        Err(_) => respond(
            &mut stream,
            404,
            "text/plain",
            b"not found\n",
            method == "GET",
        ),
    }
}

/// The file a request target names under `root`, if it is a file there: the query and
/// fragment dropped, `%XX` decoded, `/` as `index.html`; `..`, absolute or otherwise
/// escaping paths (also through a symbolic link) are refused.
fn resolve(root: &Path, target: &str) -> Option<PathBuf> {
    let path = target.split(['?', '#']).next()?;
    let decoded = percent_decode(path.strip_prefix('/')?)?;
    let relative = Path::new(&decoded);
    if !relative
        .components()
        .all(|c| matches!(c, Component::Normal(_)))
    {
        return None;
    }
    let mut file = root.join(relative);
    if file.is_dir() {
        file.push("index.html");
    }
    let file = file.canonicalize().ok()?;
    (file.starts_with(root) && file.is_file()).then_some(file)
}

/// `%XX`-decodes a URL path; None for a malformed escape, a NUL or non-UTF-8 bytes.
fn percent_decode(s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    if out.contains(&0) {
        return None;
    }
    String::from_utf8(out).ok()
}

/// The Content-Type of a file, by its extension.
fn mime(file: &Path) -> &'static str {
    match file.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "css" => "text/css; charset=utf-8",
        "wasm" => "application/wasm",
        "json" => "application/json",
        "svg" => "image/svg+xml",
        "png" => "image/png",
        "toml" | "txt" | "md" | "csv" => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

fn respond(
    stream: &mut TcpStream,
    status: u16,
    content_type: &str,
    body: &[u8],
    with_body: bool,
) -> std::io::Result<()> {
    let reason = match status {
        200 => "OK",
        404 => "Not Found",
        _ => "Method Not Allowed",
    };
    write!(
        stream,
        "HTTP/1.1 {status} {reason}\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\n\
         Cache-Control: no-cache\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n",
        body.len()
    )?;
    if with_body {
        stream.write_all(body)?;
    }
    stream.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_resolve_inside_the_root_only() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().join("site");
        std::fs::create_dir_all(root.join("sub")).unwrap();
        std::fs::write(root.join("index.html"), "i").unwrap();
        std::fs::write(root.join("a b.js"), "a").unwrap();
        std::fs::write(root.join("sub/index.html"), "s").unwrap();
        std::fs::write(dir.path().join("secret"), "s").unwrap();
        let root = root.canonicalize().unwrap();
        let got = |t: &str| resolve(&root, t).map(|p| p.strip_prefix(&root).unwrap().to_owned());
        assert_eq!(got("/"), Some("index.html".into()));
        assert_eq!(got("/?scenario=case2"), Some("index.html".into()));
        assert_eq!(got("/a%20b.js#x"), Some("a b.js".into()));
        assert_eq!(got("/sub/"), Some("sub/index.html".into()));
        for bad in [
            "/../secret",
            "/%2e%2e/secret",
            "/sub/../../secret",
            "//etc/passwd",
            "/nothing",
            "/%zz",
            "/%00",
            "index.html",
        ] {
            assert_eq!(got(bad), None, "{bad}");
        }
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(dir.path().join("secret"), root.join("link")).unwrap();
            assert_eq!(got("/link"), None, "a link out of the root");
        }
    }

    #[test]
    fn the_module_is_served_as_wasm() {
        assert_eq!(mime(Path::new("x/auvpf_web.wasm")), "application/wasm");
        assert_eq!(mime(Path::new("app.js")), "text/javascript; charset=utf-8");
        assert_eq!(mime(Path::new("Makefile")), "application/octet-stream");
    }
}
