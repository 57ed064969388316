"""quasigrasp"""
