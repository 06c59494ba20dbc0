//! `pt render --tev [HOST:PORT]`: a live view of the render in [tev](https://github.com/Tom94/tev),
//! streamed over tev's TCP protocol as tiles finish.
//!
//! The image has the mean as `R`, `G`, `B` and the variance of each pixel's mean as a second
//! layer `variance.R`, `variance.G`, `variance.B` (the names of a reference EXR). Packets are
//! little-endian, each `u32 length` (of the whole packet) then `u8 type`:
//! - CreateImage (4): `u8 grab_focus`, name `\0`, `i32 width`, `i32 height`, `i32 channels`,
//!   each channel name `\0`;
//! - UpdateImage (6): `u8 grab_focus`, name `\0`, `i32 channels`, each channel name `\0`,
//!   `i32 x, y, width, height`, per channel `i64 offset`, per channel `i64 stride`, then the
//!   `f32` values (here interleaved: offset c, stride channels).
//!
//! The network is a side show: a background thread sends, so render threads never wait on
//! it; if tev is not listening or the connection drops, one warning goes to stderr and the
//! render goes on.

use crate::error::{CliError, usage};
use pt_core::film::{Film, PixelStats};
use pt_core::render::TileView;
use std::io::Write;
use std::net::{SocketAddr, TcpStream, ToSocketAddrs};
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::Duration;

/// Where tev listens unless told otherwise.
pub const DEFAULT_ADDRESS: &str = "127.0.0.1:14158";

/// The channels sent: the mean, then the variance of the mean.
pub const CHANNELS: [&str; 6] = ["R", "G", "B", "variance.R", "variance.G", "variance.B"];

/// Packet type of CreateImage.
pub const CREATE_IMAGE: u8 = 4;
/// Packet type of UpdateImage (protocol version 3: with channel offsets and strides).
pub const UPDATE_IMAGE: u8 = 6;

/// How long to wait for tev to accept the connection.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(2);

/// Rows per UpdateImage packet of the final image.
const BAND_ROWS: u32 = 64;

/// A rectangle of pixels, [`CHANNELS`] interleaved per pixel, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    /// Left column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `CHANNELS.len()` values per pixel.
    pub data: Vec<f32>,
}

impl Block {
    /// The block of `pixels` (row-major, `width` x `height`) at (`x`, `y`).
    pub fn new(x: u32, y: u32, width: u32, height: u32, pixels: &[PixelStats]) -> Block {
        let data = pixels
            .iter()
            .flat_map(|p| {
                let (m, v) = (p.mean(), p.variance_of_mean());
                [m[0], m[1], m[2], v[0], v[1], v[2]].map(|x| x as f32)
            })
            .collect();
        Block {
            x,
            y,
            width,
            height,
            data,
        }
    }

    /// The block of a finished tile.
    pub fn of_tile(t: &TileView<'_>) -> Block {
        Block::new(t.x0, t.y0, t.width, t.height, t.pixels)
    }
}

fn push_str(bytes: &mut Vec<u8>, s: &str) {
    bytes.extend_from_slice(s.as_bytes());
    bytes.push(0);
}

fn with_length(mut bytes: Vec<u8>) -> Vec<u8> {
    let n = u32::try_from(bytes.len()).unwrap_or(u32::MAX);
    bytes[..4].copy_from_slice(&n.to_le_bytes());
    bytes
}

/// The CreateImage packet of an image `name` of `width` x `height` with [`CHANNELS`].
pub fn create_image(name: &str, width: u32, height: u32) -> Vec<u8> {
    let mut b = vec![0; 4];
    b.push(CREATE_IMAGE);
    b.push(1);
    push_str(&mut b, name);
    for v in [width as i32, height as i32, CHANNELS.len() as i32] {
        b.extend_from_slice(&v.to_le_bytes());
    }
    for c in CHANNELS {
        push_str(&mut b, c);
    }
    with_length(b)
}

/// The UpdateImage packet that writes `block` into image `name`.
pub fn update_image(name: &str, block: &Block) -> Vec<u8> {
    let n = CHANNELS.len();
    let mut b = Vec::with_capacity(64 + 4 * block.data.len());
    b.extend_from_slice(&[0; 4]);
    b.push(UPDATE_IMAGE);
    b.push(0);
    push_str(&mut b, name);
    b.extend_from_slice(&(n as i32).to_le_bytes());
    for c in CHANNELS {
        push_str(&mut b, c);
    }
    for v in [block.x, block.y, block.width, block.height] {
        b.extend_from_slice(&(v as i32).to_le_bytes());
    }
    for c in 0..n {
        b.extend_from_slice(&(c as i64).to_le_bytes());
    }
    for _ in 0..n {
        b.extend_from_slice(&(n as i64).to_le_bytes());
    }
    for v in &block.data {
        b.extend_from_slice(&v.to_le_bytes());
    }
    with_length(b)
}

/// Checks a `--tev` address: `HOST:PORT` with a port number.
pub fn check_address(address: &str) -> Result<(), CliError> {
    match address.rsplit_once(':') {
        Some((host, port)) if !host.is_empty() && port.parse::<u16>().is_ok() => Ok(()),
        _ => Err(usage(format!(
            "--tev {address}: expected HOST:PORT, e.g. {DEFAULT_ADDRESS}"
        ))),
    }
}

/// A live view in tev: blocks go to a background thread that sends them.
pub struct Preview {
    sender: Option<mpsc::Sender<Block>>,
    thread: Option<JoinHandle<()>>,
}

fn connect(address: &str) -> std::io::Result<TcpStream> {
    let addrs: Vec<SocketAddr> = address.to_socket_addrs()?.collect();
    let mut last = std::io::Error::other("the address resolves to nothing");
    for a in addrs {
        match TcpStream::connect_timeout(&a, CONNECT_TIMEOUT) {
            Ok(s) => return Ok(s),
            Err(e) => last = e,
        }
    }
    Err(last)
}

fn warn(address: &str, e: &std::io::Error) {
    eprintln!("warning: tev at {address}: {e}; rendering without the live view");
}

impl Preview {
    /// Connects to tev at `address` and creates the image `name` of `width` x `height`; if
    /// that fails, warns once and returns a preview that sends nothing.
    pub fn connect(address: &str, name: &str, width: u32, height: u32) -> Preview {
        let mut stream = match connect(address).and_then(|mut s| {
            s.write_all(&create_image(name, width, height))?;
            Ok(s)
        }) {
            Ok(s) => s,
            Err(e) => {
                warn(address, &e);
                return Preview {
                    sender: None,
                    thread: None,
                };
            }
        };
        let (sender, receiver) = mpsc::channel::<Block>();
        let (address, name) = (address.to_string(), name.to_string());
        let thread = std::thread::spawn(move || {
            for block in receiver {
                if let Err(e) = stream.write_all(&update_image(&name, &block)) {
                    warn(&address, &e);
                    return;
                }
            }
        });
        Preview {
            sender: Some(sender),
            thread: Some(thread),
        }
    }

    /// Queues `block` to be sent (nothing if there is no connection).
    pub fn send(&self, block: Block) {
        if let Some(s) = &self.sender {
            // A closed channel means the connection dropped and was reported.
            let _ = s.send(block);
        }
    }

    /// Sends the whole of `film`, waits until everything queued is sent and closes the
    /// connection.
    pub fn finish(mut self, film: &Film) {
        let w = film.width as usize;
        for y in (0..film.height).step_by(BAND_ROWS as usize) {
            let h = BAND_ROWS.min(film.height - y);
            let rows = &film.pixels[y as usize * w..(y + h) as usize * w];
            self.send(Block::new(0, y, film.width, h, rows));
        }
        self.sender = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn addresses_need_a_host_and_a_port() {
        assert!(check_address(DEFAULT_ADDRESS).is_ok());
        assert!(check_address("render-box:9000").is_ok());
        for bad in ["localhost", ":14158", "host:port", "host:99999"] {
            assert!(check_address(bad).is_err(), "{bad}");
        }
    }

    /// The length field counts the whole packet, and a packet starts with its type.
    #[test]
    fn packets_carry_their_length_and_type() {
        let p = create_image("x", 2, 3);
        assert_eq!(
            u32::from_le_bytes([p[0], p[1], p[2], p[3]]) as usize,
            p.len()
        );
        assert_eq!(p[4], CREATE_IMAGE);
        let block = Block {
            x: 1,
            y: 2,
            width: 1,
            height: 1,
            data: vec![0.5; 6],
        };
        let p = update_image("x", &block);
        assert_eq!(
            u32::from_le_bytes([p[0], p[1], p[2], p[3]]) as usize,
            p.len()
        );
        assert_eq!(p[4], UPDATE_IMAGE);
        assert_eq!(&p[p.len() - 4..], &0.5f32.to_le_bytes());
    }
}
