# libFuzzer targets (clang), added with the protocol decoders.
