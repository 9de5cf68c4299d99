//! The HTML viewer in a real browser: Debian's headless Chromium driven through chromedriver's
//! WebDriver protocol (plain HTTP + JSON, spoken here over a TCP socket, so the test needs no
//! async stack). On a run built for the test (one bot walking along +x at exactly v0, no noise,
//! no walls), it checks that the page loads with no console errors, that the slider moved by the
//! keyboard reaches a chosen frame, that the canvas shows the bot at the pixel the plane-to-pixel
//! formula of `docs/movies.md` puts it (computed here from the physics, not from the page), and
//! that play advances time. It saves a screenshot to look at.
//!
//! Without chromium and chromedriver it prints SKIP; under CI (env CI set) it fails instead.

mod common;

use common::{bin, fresh_dir};
use serde_json::{Value, json};
use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn have(cmd: &str) -> bool {
    Command::new(cmd)
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// chromedriver, stopped when the test ends (also on failure).
struct Driver {
    child: Child,
    port: u16,
}

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Driver {
    fn start() -> Driver {
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .and_then(|l| l.local_addr())
            .expect("a free port")
            .port();
        let child = Command::new("chromedriver")
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromedriver starts");
        let d = Driver { child, port };
        let t0 = Instant::now();
        while t0.elapsed() < Duration::from_secs(20) {
            if let Ok(v) = d.call("GET", "/status", None)
                && v["value"]["ready"] == json!(true)
            {
                return d;
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        panic!("chromedriver did not become ready on port {port}");
    }

    /// One WebDriver command: HTTP/1.1 with `Connection: close`, JSON in and out.
    fn call(&self, method: &str, path: &str, body: Option<Value>) -> Result<Value, String> {
        let mut s = TcpStream::connect(("127.0.0.1", self.port)).map_err(|e| e.to_string())?;
        s.set_read_timeout(Some(Duration::from_secs(60))).ok();
        let body = body.map(|b| b.to_string()).unwrap_or_default();
        let req = format!(
            "{method} {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
            body.len()
        );
        s.write_all(req.as_bytes()).map_err(|e| e.to_string())?;
        // chromedriver keeps the socket open after its reply: read the header, then exactly
        // Content-Length bytes (or chunks up to the terminating one).
        let mut resp = Vec::new();
        let mut buf = [0u8; 65536];
        let head_end = loop {
            if let Some(k) = resp.windows(4).position(|w| w == b"\r\n\r\n") {
                break k + 4;
            }
            let n = s.read(&mut buf).map_err(|e| e.to_string())?;
            if n == 0 {
                return Err(format!("{method} {path}: connection closed before a reply"));
            }
            resp.extend_from_slice(&buf[..n]);
        };
        let head = String::from_utf8_lossy(&resp[..head_end]).into_owned();
        let lower = head.to_ascii_lowercase();
        let length = lower.lines().find_map(|l| {
            l.strip_prefix("content-length:")
                .and_then(|v| v.trim().parse::<usize>().ok())
        });
        let chunked = lower.contains("transfer-encoding: chunked");
        loop {
            let body = &resp[head_end..];
            let done = match length {
                Some(n) => body.len() >= n,
                None if chunked => body.windows(5).any(|w| w == b"0\r\n\r\n"),
                None => false,
            };
            if done {
                break;
            }
            let n = s.read(&mut buf).map_err(|e| e.to_string())?;
            if n == 0 {
                break;
            }
            resp.extend_from_slice(&buf[..n]);
        }
        let body = String::from_utf8_lossy(&resp[head_end..]).into_owned();
        let payload = if chunked { dechunk(&body) } else { body };
        let v: Value = serde_json::from_str(&payload).map_err(|e| format!("{e}: {payload}"))?;
        if !head.starts_with("HTTP/1.1 200") {
            return Err(format!("{method} {path}: {head}: {payload}"));
        }
        Ok(v)
    }
}

fn dechunk(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while let Some((size, tail)) = rest.split_once("\r\n") {
        let n = usize::from_str_radix(size.trim(), 16).unwrap_or(0);
        if n == 0 || tail.len() < n {
            break;
        }
        out.push_str(&tail[..n]);
        rest = tail[n..].trim_start_matches("\r\n");
    }
    out
}

/// A browser session on the driver.
struct Session<'a> {
    d: &'a Driver,
    id: String,
}

impl Drop for Session<'_> {
    fn drop(&mut self) {
        let _ = self
            .d
            .call("DELETE", &format!("/session/{}", self.id), None);
    }
}

impl Session<'_> {
    fn cmd(&self, method: &str, what: &str, body: Option<Value>) -> Value {
        let path = format!("/session/{}{what}", self.id);
        self.d
            .call(method, &path, body)
            .unwrap_or_else(|e| panic!("{e}"))["value"]
            .take()
    }

    fn js(&self, script: &str) -> Value {
        self.cmd(
            "POST",
            "/execute/sync",
            Some(json!({"script": script, "args": []})),
        )
    }

    fn element(&self, css: &str) -> String {
        let v = self.cmd(
            "POST",
            "/element",
            Some(json!({"using": "css selector", "value": css})),
        );
        v.as_object()
            .and_then(|o| o.values().next())
            .and_then(Value::as_str)
            .unwrap_or_else(|| panic!("no element {css}: {v}"))
            .to_string()
    }

    fn text(&self, css: &str) -> String {
        let e = self.element(css);
        self.cmd("GET", &format!("/element/{e}/text"), None)
            .as_str()
            .unwrap_or_default()
            .to_string()
    }

    fn click(&self, css: &str) {
        let e = self.element(css);
        self.cmd("POST", &format!("/element/{e}/click"), Some(json!({})));
    }

    fn keys(&self, css: &str, keys: &str) {
        let e = self.element(css);
        self.cmd(
            "POST",
            &format!("/element/{e}/value"),
            Some(json!({"text": keys})),
        );
    }

    /// RGBA of canvas `id`'s pixel (x, y).
    fn pixel(&self, id: &str, (x, y): (f64, f64)) -> [u8; 4] {
        let v = self.js(&format!(
            "return Array.from(document.getElementById('{id}').getContext('2d').getImageData({}, {}, 1, 1).data);",
            x.floor(),
            y.floor()
        ));
        let a: Vec<u8> = v
            .as_array()
            .expect("pixel array")
            .iter()
            .map(|c| c.as_u64().unwrap_or(0) as u8)
            .collect();
        [a[0], a[1], a[2], a[3]]
    }
}

fn base64(s: &str) -> Vec<u8> {
    let val = |c: u8| match c {
        b'A'..=b'Z' => Some(c - b'A'),
        b'a'..=b'z' => Some(c - b'a' + 26),
        b'0'..=b'9' => Some(c - b'0' + 52),
        b'+' => Some(62),
        b'/' => Some(63),
        _ => None,
    };
    let bits: Vec<u8> = s.bytes().filter_map(val).collect();
    bits.chunks(4)
        .flat_map(|c| {
            let n = c
                .iter()
                .enumerate()
                .fold(0u32, |a, (i, &v)| a | (v as u32) << (18 - 6 * i));
            let b = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
            b.into_iter()
                .take(c.len().saturating_sub(1))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// One free bot walking along +x at v0 = 2 cm/s from the origin, no noise, no walls: at time t
/// it is at (2t, 0) exactly, whatever the engine's details.
const SCENE: &str = "description = \"viewer test: one bot walking along +x\"
[physics]
v0 = 2.0
d = 1.5
d_t = 0
d_r = 0
[integrator]
dt = 1e-3
duration = 10
record_every = 100
[[bot]]
position = [0, 0]
heading = 0
";

#[test]
fn the_viewer_plays_a_known_run_in_a_real_browser() {
    if !(have("chromium") && have("chromedriver")) {
        assert!(
            std::env::var_os("CI").is_none(),
            "chromium/chromedriver missing under CI: bash scripts/setup-test-tools.sh"
        );
        eprintln!("SKIP viewer browser test: chromium or chromedriver not installed");
        return;
    }
    let dir = fresh_dir("viewer", "walk");
    let scene = dir.join("walk.toml");
    std::fs::write(&scene, SCENE).expect("scene");
    let run = dir.join("walk.h5");
    let ok = |c: &mut Command| {
        let o = c.output().expect("runs");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    ok(bin()
        .arg("simulate")
        .arg(&scene)
        .args(["--seed", "1", "--out"])
        .arg(&run));
    let page = dir.join("viewer.html");
    let (w, h) = (400.0, 300.0);
    ok(bin()
        .arg("view")
        .arg(&run)
        .args(["--width", "400", "--height", "300", "--out"])
        .arg(&page));

    // The box the page must show, from the physics: the bot spans x in [0, 20], y = 0; padded by
    // two diameters, then grown about its centre to the canvas's 4:3.
    let (v0, d, span) = (2.0, 1.5, 10.0);
    let (x0, x1) = (-2.0 * d, v0 * span + 2.0 * d);
    let half_h = (x1 - x0) * h / w / 2.0;
    let (y0, y1) = (-half_h, half_h);
    let to_px = |x: f64, y: f64| ((x - x0) / (x1 - x0) * w, (y1 - y) / (y1 - y0) * h);
    let radius_px = 0.5 * d * w / (x1 - x0);

    let driver = Driver::start();
    let caps = json!({"capabilities": {"alwaysMatch": {
        "browserName": "chrome",
        "goog:chromeOptions": {
            "binary": "/usr/bin/chromium",
            "args": ["--headless", "--no-sandbox", "--disable-gpu",
                     "--disable-background-networking", "--window-size=1000,700"]
        },
        "goog:loggingPrefs": {"browser": "ALL"}
    }}});
    let created = driver
        .call("POST", "/session", Some(caps))
        .expect("a browser session");
    let session = Session {
        d: &driver,
        id: created["value"]["sessionId"]
            .as_str()
            .expect("session id")
            .to_string(),
    };
    let url = format!(
        "file://{}",
        page.canonicalize().expect("page path").display()
    );
    session.cmd("POST", "/url", Some(json!({"url": url})));

    // Loaded, no errors.
    assert_eq!(session.text("#time"), "t = 0.00 s");
    assert_eq!(session.js("return window.linkbotsErrors.length;"), json!(0));

    let blue = [0, 114, 178, 255];
    let white = [255, 255, 255, 255];
    // The run wanders 20 cm, far beyond its one-bot chain: the camera follows it by default, so
    // the bot sits at the canvas's centre (checked half a radius behind it: the white heading
    // tick runs forward from the centre).
    assert_eq!(
        session.js("return document.getElementById('follow').checked;"),
        json!(true)
    );
    let follow_r = 0.5 * d * w / 15.0;
    assert_eq!(
        session.pixel("clip-0", (w / 2.0 - 0.5 * follow_r, h / 2.0)),
        blue
    );
    // The whole run from here on: the bot at frame 0 is where the physics puts it.
    session.click("#follow");
    let behind = |x: f64| {
        let (px, py) = to_px(x, 0.0);
        (px - 0.5 * radius_px, py)
    };
    assert_eq!(session.pixel("clip-0", behind(0.0)), blue, "frame 0");
    assert_eq!(
        session.pixel("clip-0", behind(10.0)),
        white,
        "not yet at x = 10"
    );

    // The slider, driven from the keyboard: Home, then 50 steps right = frame 50, t = 5 s.
    session.click("#slider");
    let right = "\u{E014}".repeat(50);
    session.keys("#slider", &format!("\u{E011}{right}"));
    assert_eq!(session.text("#time"), "t = 5.00 s");
    assert_eq!(
        session.js("return window.linkbotsViewer.frame();"),
        json!(50)
    );
    assert_eq!(
        session.pixel("clip-0", behind(10.0)),
        blue,
        "frame 50: x = 10 cm"
    );
    assert_ne!(session.pixel("clip-0", behind(0.0)), blue, "left the start");
    // Nothing a diameter and a half above the walker.
    let (px, py) = to_px(10.0, 1.5 * d);
    assert_eq!(session.pixel("clip-0", (px, py)), white);

    // Play advances time; pause stops it.
    session.keys("#slider", "\u{E011}");
    session.click("#play");
    std::thread::sleep(Duration::from_millis(800));
    session.click("#play");
    let t = session
        .js("return window.linkbotsViewer.time();")
        .as_f64()
        .expect("time");
    assert!(
        t > 0.2 && t < 5.0,
        "played {t} s of simulated time in 0.8 s at 1x"
    );
    let shown: f64 = session
        .text("#time")
        .trim_start_matches("t = ")
        .trim_end_matches(" s")
        .parse()
        .expect("time label");
    assert!((shown - t).abs() < 0.01, "label {shown} vs time {t}");

    // The console: nothing at SEVERE level, and the page's own error hook is empty.
    let logs = session.cmd("POST", "/se/log", Some(json!({"type": "browser"})));
    let severe: Vec<&Value> = logs
        .as_array()
        .map(|a| a.iter().filter(|e| e["level"] == json!("SEVERE")).collect())
        .unwrap_or_default();
    assert!(severe.is_empty(), "console errors: {severe:?}");
    assert_eq!(session.js("return window.linkbotsErrors.length;"), json!(0));

    // A screenshot to look at (the note says where).
    session.keys("#slider", &format!("\u{E011}{right}"));
    let png = base64(
        session
            .cmd("GET", "/screenshot", None)
            .as_str()
            .unwrap_or(""),
    );
    assert_eq!(&png[1..4], b"PNG");
    let shot = Path::new(env!("CARGO_TARGET_TMPDIR")).join("viewer-screenshot.png");
    std::fs::write(&shot, &png).expect("screenshot");
    eprintln!("viewer screenshot: {}", shot.display());
}
