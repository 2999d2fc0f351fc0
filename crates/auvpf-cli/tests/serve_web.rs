//! `auvpf serve-web` over real HTTP: the page's files with the types a browser needs,
//! nothing outside the directory, bad flags refused with exit 2. (The page itself, served
//! this way, is tested in headless Chromium by `crates/auvpf-web/tests/browser.rs`.)

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};

/// The server, killed when dropped.
struct Server {
    child: Child,
    addr: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn serve(dir: &std::path::Path) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_auvpf"))
        .args(["serve-web", "--port", "0", "--dir"])
        .arg(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    // "serving DIR at http://127.0.0.1:PORT/ (Ctrl-C stops)"
    let addr = line
        .split("http://")
        .nth(1)
        .and_then(|r| r.split('/').next())
        .unwrap_or_else(|| panic!("no address in {line:?}"))
        .to_string();
    Server { child, addr }
}

/// (status, headers, body) of one request.
fn http(addr: &str, request_line: &str) -> (u16, String, Vec<u8>) {
    let mut s = TcpStream::connect(addr).unwrap();
    write!(s, "{request_line}\r\nHost: {addr}\r\n\r\n").unwrap();
    let mut raw = Vec::new();
    s.read_to_end(&mut raw).unwrap();
    let split = raw.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
    let head = String::from_utf8(raw[..split].to_vec()).unwrap();
    let status = head.split_whitespace().nth(1).unwrap().parse().unwrap();
    (status, head, raw[split + 4..].to_vec())
}

#[test]
fn serves_the_page_and_nothing_else() {
    let tmp = tempfile::tempdir().unwrap();
    let site = tmp.path().join("dist");
    std::fs::create_dir(&site).unwrap();
    std::fs::write(site.join("index.html"), "<!DOCTYPE html><p>hi</p>").unwrap();
    let wasm = [0u8, b'a', b's', b'm', 1, 0, 0, 0];
    std::fs::write(site.join("auvpf_web.wasm"), wasm).unwrap();
    std::fs::write(tmp.path().join("secret.txt"), "do not serve").unwrap();
    let server = serve(&site);

    let (status, head, body) = http(&server.addr, "GET / HTTP/1.1");
    assert_eq!(status, 200, "{head}");
    assert!(
        head.contains("Content-Type: text/html; charset=utf-8"),
        "{head}"
    );
    assert_eq!(body, b"<!DOCTYPE html><p>hi</p>");

    let (status, head, body) = http(&server.addr, "GET /auvpf_web.wasm HTTP/1.1");
    assert_eq!(status, 200);
    assert!(head.contains("Content-Type: application/wasm"), "{head}");
    assert!(head.contains("Content-Length: 8"), "{head}");
    assert_eq!(body, wasm);

    let (status, head, body) = http(&server.addr, "HEAD /auvpf_web.wasm HTTP/1.1");
    assert_eq!((status, body.len()), (200, 0), "{head}");
    assert!(head.contains("Content-Length: 8"), "{head}");

    for escape in ["/../secret.txt", "/%2e%2e/secret.txt", "/nothing.js"] {
        let (status, _, body) = http(&server.addr, &format!("GET {escape} HTTP/1.1"));
        assert_eq!(status, 404, "{escape}");
        assert!(!String::from_utf8_lossy(&body).contains("do not serve"));
    }
    assert_eq!(http(&server.addr, "POST / HTTP/1.1").0, 405);
}

#[test]
fn a_missing_page_is_refused_with_the_build_command() {
    let tmp = tempfile::tempdir().unwrap();
    for dir in [tmp.path().join("nowhere"), tmp.path().to_path_buf()] {
        let o = Command::new(env!("CARGO_BIN_EXE_auvpf"))
            .args(["serve-web", "--port", "0", "--dir"])
            .arg(&dir)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.contains("--dir") && err.contains("scripts/build-web.sh"),
            "{err}"
        );
    }
}
