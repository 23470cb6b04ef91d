"""irregularity"""
