    {"none", 0x0ULL},
