fn main() {
    println!("tikitaka");
}
