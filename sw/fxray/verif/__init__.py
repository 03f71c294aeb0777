"""Verification support: build and run cocotb benches from FuseSoC core files, and the shared unit bench."""
