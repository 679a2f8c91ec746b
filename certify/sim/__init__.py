"""certify.sim"""
