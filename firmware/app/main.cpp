#include "firmware/app/pickline_app.hpp"

int main(int argc, char** argv) { return pickline::runPickline(argc, argv); }
