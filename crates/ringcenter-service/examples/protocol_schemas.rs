//! Print the protocol's JSON Schemas as docs/protocol.md holds them.
fn main() {
    print!("{}", ringcenter_service::protocol::schemas_markdown());
}
