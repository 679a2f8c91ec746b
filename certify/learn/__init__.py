"""certify.learn"""
