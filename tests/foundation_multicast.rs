//! Multicast over loopback: one sender, two receivers on the same group and port (SO_REUSEADDR
//! and SO_REUSEPORT), both get the datagram. Needs the group routed to `lo` on machines whose
//! default route is elsewhere: `ip route replace 224.0.0.0/4 dev lo` (the CI script does it).

use std::net::Ipv4Addr;
use std::time::Duration;

use tikitaka::io::multicast::{self, Endpoint};

const HINT: &str = "no multicast datagram arrived over loopback; route the group to lo with \
                    `sudo ip route replace 224.0.0.0/4 dev lo` (the CI script does this)";

#[tokio::test]
async fn two_receivers_on_one_group_and_port_both_receive() {
    let port = 20_000 + (rand::random::<u16>() % 40_000);
    let ep = Endpoint::new(Ipv4Addr::new(224, 5, 23, 99), port).on(Ipv4Addr::LOCALHOST);
    let a = multicast::receiver(&ep).expect("first receiver");
    let b = multicast::receiver(&ep).expect("second receiver on the same port (SO_REUSEPORT)");
    let tx = multicast::sender(&ep, 1).expect("sender");
    let payload = format!("tikitaka multicast test {port}").into_bytes();
    // Send a few times: the first datagram can race the kernel's group join.
    let mut got = [None, None];
    for _ in 0..20 {
        tx.send(&payload).await.expect("send");
        for (i, sock) in [&a, &b].into_iter().enumerate() {
            if got[i].is_some() {
                continue;
            }
            let mut buf = [0u8; 256];
            if let Ok(Ok((n, _))) =
                tokio::time::timeout(Duration::from_millis(100), sock.recv_from(&mut buf)).await
            {
                got[i] = Some(buf[..n].to_vec());
            }
        }
        if got.iter().all(Option::is_some) {
            break;
        }
    }
    assert!(got.iter().any(Option::is_some), "{HINT}");
    assert_eq!(
        got[0].as_deref(),
        Some(payload.as_slice()),
        "receiver 1: {HINT}"
    );
    assert_eq!(
        got[1].as_deref(),
        Some(payload.as_slice()),
        "receiver 2: {HINT}"
    );
}

#[tokio::test]
async fn unicast_sender_reaches_a_local_socket() {
    let rx = tokio::net::UdpSocket::bind((Ipv4Addr::LOCALHOST, 0))
        .await
        .unwrap();
    let tx = multicast::unicast_sender(rx.local_addr().unwrap())
        .await
        .unwrap();
    tx.send(b"grsim").await.unwrap();
    let mut buf = [0u8; 16];
    let (n, _) = tokio::time::timeout(Duration::from_secs(2), rx.recv_from(&mut buf))
        .await
        .expect("a datagram within 2 s")
        .unwrap();
    assert_eq!(&buf[..n], b"grsim");
}

#[test]
fn a_unicast_address_is_not_a_group() {
    let ep = Endpoint::new(Ipv4Addr::new(10, 0, 0, 1), 10006);
    let err = multicast::receiver_std(&ep).unwrap_err();
    assert!(err.to_string().contains("not a multicast group"), "{err}");
}
