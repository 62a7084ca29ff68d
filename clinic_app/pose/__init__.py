"""clinic_app.pose"""
