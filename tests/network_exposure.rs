//! What a default `tikitaka sim`, `tikitaka run` and `tikitaka referee` open to the network: every UDP or TCP
//! socket they hold must be bound to loopback (or be a multicast receiver bound to its group),
//! and the multicast groups they join must be joined on `lo` only. Anyone on the network could
//! otherwise move robots or teleport the ball.
//!
//! Linux only: the sockets are read from /proc/<pid>/fd and /proc/net/{udp,tcp,igmp}.

#![cfg(target_os = "linux")]

use std::collections::HashSet;
use std::net::Ipv4Addr;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// Socket inodes a process holds.
fn socket_inodes(pid: u32) -> HashSet<u64> {
    let mut inodes = HashSet::new();
    let Ok(dir) = std::fs::read_dir(format!("/proc/{pid}/fd")) else {
        return inodes;
    };
    for entry in dir.flatten() {
        if let Ok(target) = std::fs::read_link(entry.path()) {
            let t = target.to_string_lossy();
            if let Some(n) = t.strip_prefix("socket:[").and_then(|r| r.strip_suffix(']')) {
                if let Ok(n) = n.parse() {
                    inodes.insert(n);
                }
            }
        }
    }
    inodes
}

/// `0100007F:4E2B` (little-endian hex address, hex port) as an address and port.
fn parse_addr(s: &str) -> (Ipv4Addr, u16) {
    let (a, p) = s.split_once(':').expect("address:port");
    let a = u32::from_str_radix(a, 16).expect("hex address");
    let p = u16::from_str_radix(p, 16).expect("hex port");
    (Ipv4Addr::from(a.swap_bytes()), p)
}

/// (protocol, local address, port) of the IPv4 sockets with these inodes.
fn local_addresses(inodes: &HashSet<u64>) -> Vec<(&'static str, Ipv4Addr, u16)> {
    let mut out = Vec::new();
    for proto in ["udp", "tcp"] {
        let table = std::fs::read_to_string(format!("/proc/net/{proto}")).unwrap_or_default();
        for line in table.lines().skip(1) {
            let f: Vec<&str> = line.split_whitespace().collect();
            if f.len() < 10 {
                continue;
            }
            if let Ok(inode) = f[9].parse::<u64>() {
                if inodes.contains(&inode) {
                    let (a, p) = parse_addr(f[1]);
                    out.push((proto, a, p));
                }
            }
        }
    }
    out
}

/// IPv6 sockets among these inodes (none is expected: every command binds IPv4).
fn ipv6_sockets(inodes: &HashSet<u64>) -> usize {
    ["udp6", "tcp6"]
        .iter()
        .map(|p| std::fs::read_to_string(format!("/proc/net/{p}")).unwrap_or_default())
        .flat_map(|t| {
            t.lines()
                .skip(1)
                .filter_map(|l| l.split_whitespace().nth(9)?.parse::<u64>().ok())
                .collect::<Vec<_>>()
        })
        .filter(|i| inodes.contains(i))
        .count()
}

/// Devices on which `group` is joined, from /proc/net/igmp.
fn igmp_devices(group: Ipv4Addr) -> Vec<String> {
    let hex = format!("{:08X}", u32::from(group).swap_bytes());
    let table = std::fs::read_to_string("/proc/net/igmp").unwrap_or_default();
    let mut device = String::new();
    let mut out = Vec::new();
    for line in table.lines().skip(1) {
        if !line.starts_with('\t') && !line.starts_with(' ') {
            device = line.split_whitespace().nth(1).unwrap_or("").to_string();
        } else if line.split_whitespace().next() == Some(hex.as_str()) {
            out.push(device.clone());
        }
    }
    out
}

fn start(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_tikitaka"))
        .args(args)
        .env("RUST_LOG", "warn")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start tikitaka")
}

#[test]
fn default_sim_and_run_bind_loopback_only() {
    // The defaults, no --config: what a user gets.
    let mut sim = start(&["sim", "--seconds", "8"]);
    let mut run = start(&["run", "--color", "blue", "--seconds", "6"]);
    let mut referee = start(&["referee", "--seconds", "6"]);
    std::thread::sleep(Duration::from_secs(3));
    let mut problems = Vec::new();
    let mut seen = 0;
    for (name, child) in [("sim", &sim), ("run", &run), ("referee", &referee)] {
        let inodes = socket_inodes(child.id());
        let addrs = local_addresses(&inodes);
        seen += addrs.len();
        for (proto, a, p) in &addrs {
            if !(a.is_loopback() || a.is_multicast()) {
                problems.push(format!("{name}: {proto} socket bound to {a}:{p}"));
            }
        }
        if ipv6_sockets(&inodes) > 0 {
            problems.push(format!("{name}: IPv6 sockets open"));
        }
        eprintln!("{name}: {addrs:?}");
    }
    for group in [Ipv4Addr::new(224, 5, 23, 2), Ipv4Addr::new(224, 5, 23, 1)] {
        for dev in igmp_devices(group) {
            if dev != "lo" {
                problems.push(format!("multicast group {group} joined on {dev}"));
            }
        }
    }
    for child in [&mut sim, &mut run, &mut referee] {
        let _ = child.kill();
        let _ = child.wait();
    }
    assert!(
        seen >= 8,
        "expected the sim's, run's and referee's sockets, found {seen}"
    );
    assert!(problems.is_empty(), "open beyond loopback: {problems:#?}");
}
