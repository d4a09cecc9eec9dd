fn main() {
    println!("softlub {}", env!("CARGO_PKG_VERSION"));
}
