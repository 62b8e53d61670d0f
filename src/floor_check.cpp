// The floors' link check (src/CMakeLists.txt): a program that uses nothing, linked with one floor
// whole, so that every symbol the floor's objects need must come from the floors below it.
int main() { return 0; }
