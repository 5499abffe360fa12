//! The peer `scripts/bench-sweep` measures `dtcheck eval` against: a plain
//! program with the csv crate and the note's formula as written in
//! binary64, reading the CSV from the file named by its first argument and
//! writing it with a `dt` column to the second (what a user would write in
//! forty lines). Not part of dtcheck; no checks beyond the parse.

use std::error::Error;

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (input, output) = match args.as_slice() {
        [_, input, output] => (input, output),
        _ => return Err("usage: sweep_csv_peer INPUT.csv OUTPUT.csv".into()),
    };
    let mut reader = csv::Reader::from_path(input)?;
    let mut writer = csv::Writer::from_path(output)?;
    let headers = reader.byte_headers()?.clone();
    let names = ["A", "B", "C", "H", "sigma", "nu", "eta", "rho"];
    let mut at = [0; 8];
    for (slot, name) in at.iter_mut().zip(names) {
        *slot = headers
            .iter()
            .position(|h| h == name.as_bytes())
            .ok_or(format!("no column {name}"))?;
    }
    let mut out_headers = headers.clone();
    out_headers.push_field(b"dt");
    writer.write_byte_record(&out_headers)?;
    let mut record = csv::ByteRecord::new();
    let mut buffer = ryu::Buffer::new();
    while reader.read_byte_record(&mut record)? {
        let mut v = [0.0f64; 8];
        for (x, &i) in v.iter_mut().zip(&at) {
            *x = std::str::from_utf8(&record[i])?.parse()?;
        }
        let [a, b, c, h, sigma, nu, eta, rho] = v;
        let bb = a * b * c * eta * h / (sigma * nu);
        let cc = a * b * rho * h * h * h / (sigma * nu);
        let dt = bb / 2.0 + (bb * bb / 4.0 + cc).sqrt();
        record.push_field(buffer.format(dt).as_bytes());
        writer.write_byte_record(&record)?;
    }
    writer.flush()?;
    Ok(())
}
