//! Prints mf4-rs's view of each channel group of an MDF4 file: for a person comparing
//! roadid's reading with another tool's. `cargo run -p roadid-io --example mdf_groups FILE`.

use mf4_rs::api::mdf::MDF;

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: mdf_groups FILE");
        std::process::exit(2);
    };
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("{path}: {e}");
            std::process::exit(2);
        }
    };
    let mdf = match MDF::from_bytes(bytes) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("{path}: {e}");
            std::process::exit(1);
        }
    };
    for (g, group) in mdf.channel_groups().iter().enumerate() {
        let cg = &group.raw_channel_group().block;
        let dg = &group.raw_data_group().block;
        println!(
            "group {g}: records {} of {} bytes (+{} invalidation), record id {} bytes, {} channel groups in its data group",
            cg.cycles_nr,
            cg.samples_byte_nr,
            cg.invalidation_bytes_nr,
            dg.record_id_len,
            group.raw_data_group().channel_groups.len()
        );
        for channel in group.channels() {
            let b = channel.block();
            let name = channel.name().ok().flatten().unwrap_or_default();
            let values = channel.values_as_f64().map(|v| v.len());
            println!(
                "  {name:?}: type {} sync {} data {:?} byte {} bit {}+{} flags {:#x} -> {values:?}",
                b.channel_type,
                b.sync_type,
                b.data_type,
                b.byte_offset,
                b.bit_offset,
                b.bit_count,
                b.flags
            );
        }
    }
}
