fn main() {
    std::process::exit(ricochet::cli::main());
}
