//! `adjmap`: placeholder CLI.
fn main() {
    println!("adjmap: not yet implemented");
}
