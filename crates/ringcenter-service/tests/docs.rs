//! docs/protocol.md holds the schemas generated from the protocol's types, as they are now.

#[test]
fn docs_protocol_md_holds_the_schemas() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/protocol.md")).expect("docs/protocol.md");
    assert!(
        doc.contains(&ringcenter_service::protocol::schemas_markdown()),
        "docs/protocol.md must hold the schemas as `cargo run -p ringcenter-service --example protocol_schemas` prints them"
    );
}
