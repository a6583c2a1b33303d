fn main() {
    roadid_web::mount();
}
